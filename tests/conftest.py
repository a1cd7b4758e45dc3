"""Shared fixtures: one headless GL context for the session (skips where no GL exists)."""

from __future__ import annotations

import copy
import json
import os
import shutil
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

# USD stages are read here, not in a worker process (io/usd/worker.py: about a second a stage,
# and some tests patch the readers): tests/test_usd_isolation.py reads them through the worker,
# as the editor and the command line do, crashing stages included.
os.environ.setdefault("LIGHTEDITOR_USD_IN_PROCESS", "1")

EXAMPLE = {
    "format": "lighteditor-preset", "version": 1, "name": "Three lights", "scene": "plane",
    "camera": {"position": [0, 6, 12], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y_deg": 45,
               "near": 0.1, "far": 500},
    "material": {"diffuse": [0.8, 0.8, 0.8], "specular": [0.5, 0.5, 0.5], "shininess": 32},
    "output": {"encoding": "srgb"}, "background": [0.05, 0.05, 0.07],
    "lights": [
        {"type": "ambient", "name": "fill", "color": [0.05, 0.05, 0.05]},
        {"type": "directional", "color": [0.4, 0.4, 0.35], "intensity": 1.0, "direction": [-0.2, -1, -0.3]},
        {"type": "point", "color": [1, 0.6, 0.2], "position": [2, 1.5, 1],
         "attenuation": {"constant": 1, "linear": 0.09, "quadratic": 0.032}},
        {"type": "spot", "color": [0.3, 0.6, 1], "position": [-2, 5, -1], "direction": [0.3, -1, 0.1],
         "attenuation": {"constant": 1, "linear": 0.09, "quadratic": 0.032},
         "inner_cone_deg": 25, "outer_cone_deg": 35},
    ],
}


def pytest_collection_modifyitems(config, items):
    """``.ci/run`` runs the suite once per supported Python; the tests marked ``once`` (shader
    and float64 numerics, the same on every Python: the area lights' proofs and references,
    the soak) run under the first only: its later runs set LIGHTEDITOR_ONCE_RAN=1."""
    if os.environ.get("LIGHTEDITOR_ONCE_RAN") != "1":
        return
    skip = pytest.mark.skip(reason="a `once` test: it ran under .ci/run's first Python (LIGHTEDITOR_ONCE_RAN=1)")
    for item in items:
        if item.get_closest_marker("once") is not None:
            item.add_marker(skip)


@pytest.fixture
def example_doc() -> dict:
    return copy.deepcopy(EXAMPLE)


@pytest.fixture
def write_json(tmp_path):
    def write(doc, name="preset.json") -> Path:
        p = tmp_path / name
        p.write_text(doc if isinstance(doc, str) else json.dumps(doc), encoding="utf-8")
        return p

    return write


@pytest.fixture(scope="session")
def gl_ctx():
    from lighteditor.gpu.renderer import RenderError, create_headless_context

    try:
        ctx = create_headless_context()
    except RenderError as e:
        pytest.skip(f"no OpenGL context: {e}")
    yield ctx


@pytest.fixture(scope="session")
def renderer(gl_ctx):
    from lighteditor.gpu.renderer import Renderer

    return Renderer(gl_ctx)


# ---- the editor in a headless window (tests/test_editor.py, tests/test_editor_tools.py) ----
@pytest.fixture(scope="session")
def app(tmp_path_factory, gl_ctx):
    os.environ["LIGHTEDITOR_CONFIG_DIR"] = str(tmp_path_factory.mktemp("config"))
    os.environ["LIGHTEDITOR_DIALOGS"] = "imgui"      # the same dialogs on every machine
    from lighteditor.editor.app import create_app

    a = create_app(None, window="headless", size=(1280, 1100))   # tall: the whole panel shows
    yield a


@pytest.fixture
def ed(app, tmp_path):
    """The app on a fresh copy of the seed preset, in a temporary folder."""
    src = ROOT / "presets" / "three_lights.json"
    path = tmp_path / "scene.json"
    shutil.copy(src, path)
    assert app.state.open(path)
    app.browser.close()
    app.confirm.action = None
    app.guard.notice = ""                 # a test's caught panel error stays in that test (editor/guard.py)
    app.show_help = False
    app.state.settings.screenshot_dir = str(tmp_path)
    app.state.settings.budget = type(app.state.settings)().budget   # a test's budget drag stays in that test
    # frames drawn whole, as on a machine where they fit the frame budget (the tests of the
    # budget, of reduced and banded frames, set one: test_frame_budget.py, test_editor_tools.py)
    app.state.settings.frame_budget_ms = 1e6
    for _ in range(3):
        app.wnd.render(0.0, 1 / 60)
    return app
