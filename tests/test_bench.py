"""The benchmark commands keep working (a small suite; figures are not asserted)."""

import json

import pytest

from lighteditor.cli import main


def test_small_suite_writes_table_and_plots(tmp_path, capsys):
    assert main(["bench", "--suite", "--scaling", "--precision", "--quick", "--frames", "1",
                 "--repeats", "1", "--size", "64x36", "--out-dir", str(tmp_path)]) == 0
    out = capsys.readouterr()
    text = (tmp_path / "results.md").read_text()
    assert "| scene | lights | strategy |" in text and "seed" in text and "windowed" in text
    assert "Frame time against the number of lights" in text and "camera distance" in text
    assert "llvmpipe" in text or "GL:" in text
    orbit = text.split("## Orbiting the camera", 1)[1].split("##", 1)[0]
    rows = [line for line in orbit.splitlines() if line.startswith("| ") and "scene" not in line]
    assert len(rows) == 2 * 3 and all(line.endswith("| 1 |") or line.endswith("| 0 |") for line in rows)
    assert [line.split("|")[2].strip() for line in rows[:3]] == ["10", "33", "100"]      # three budgets a scene
    for png in ("error_vs_time.png", "scaling.png"):
        assert (tmp_path / png).stat().st_size > 1000
    assert "[" in out.err and "done" in out.err            # the progress bar


def test_single_bench_reports_error_for_plane_scenes(tmp_path, capsys):
    from lighteditor.bench import generated_scene
    from lighteditor.io.preset_files import save

    f = tmp_path / "p.json"
    save(generated_scene(10), f)
    shaded = {}
    for strategy in ("seed", "culled"):
        assert main(["bench", str(f), "--strategy", strategy, "--frames", "2", "--size", "64x36"]) == 0
        d = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
        assert d["strategy"] == strategy and d["max_error_steps"] <= 1 and d["median_ms"] > 0
        assert "lights_visible_per_pixel" not in d           # the audit is opt-in: a plain bench stays quick
        assert main(["bench", str(f), "--strategy", strategy, "--frames", "2", "--size", "64x36", "--audit"]) == 0
        d = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
        # what it shades per pixel against what visibly changes a pixel (docs/audit.md)
        assert 0 < d["lights_visible_per_pixel"] <= d["lights_shaded_per_pixel"] <= 10
        shaded[strategy] = d["lights_shaded_per_pixel"]
    assert shaded["culled"] <= shaded["seed"]        # the seed design shades every light everywhere


def test_bench_needs_a_preset_or_a_suite(capsys):
    assert main(["bench"]) == 1
    assert "bench needs a PRESET" in capsys.readouterr().err
    assert main(["bench", "x.json", "--budget", "0"]) == 1
    assert "--budget must be > 0" in capsys.readouterr().err


def test_bench_model_prints_its_timings(tmp_path, capsys):
    from lighteditor.cli import main

    model = tmp_path / "sphere.glb"
    assert main(["bench", "--model", str(model), "--write-sphere", "3000", "--size", "64x48"]) == 0
    row = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert 2500 <= row["triangles"] <= 3500
    for key in ("load_ms", "first_frame_ms", "open_ms", "bvh_ms", "first_shadow_frame_ms"):
        assert row[key] > 0
    assert row["open_ms"] == pytest.approx(row["load_ms"] + row["first_frame_ms"], abs=0.2)
    assert main(["bench", "--model", str(tmp_path / "missing.glb")]) == 1


def test_bench_orbit_prints_moving_and_rest_figures(tmp_path, capsys):
    from lighteditor.cli import main

    out, preset = tmp_path / "rest.png", tmp_path / "rest.json"
    assert main(["bench", "presets/hundred_short.json", "--orbit", "--frames", "4", "--size", "96x54",
                 "--frame-budget", "1", "--out", str(out), "--out-preset", str(preset)]) == 0
    row = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    for k in ("ms_per_frame", "scale", "rest_ms", "drag_ms_per_frame", "orbit_over_drag", "max_error_steps"):
        assert k in row
    assert row["scale"] < 1.0 and row["max_error_steps"] <= 1          # moving: smaller; at rest: exact
    assert out.is_file() and json.loads(preset.read_text())["format"] == "lighteditor-preset"
    assert main(["bench", "--orbit"]) == 1


def test_bench_orbit_refuses_an_output_folder_that_does_not_exist(tmp_path, capsys):
    from lighteditor.cli import main

    for flag in ("--out", "--out-preset"):
        assert main(["bench", "presets/three_lights.json", "--orbit", "--frames", "1", "--size", "32x18",
                     flag, str(tmp_path / "nowhere" / "x")]) == 1
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "output folder" in err and "does not exist" in err


def test_bench_model_bad_arguments_are_one_line(tmp_path, capsys):
    from lighteditor.cli import main

    for argv, expected in ((["--write-sphere", "-5"], "--write-sphere must be at least 1 triangle"),
                           (["--write-sphere", "100"], "cannot write")):
        target = tmp_path / "nowhere" / "s.glb" if expected == "cannot write" else tmp_path / "s.glb"
        assert main(["bench", "--model", str(target), *argv]) == 1
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and expected in err


def test_side_by_side_turns_the_order_each_round(monkeypatch):
    """Every key once a round, the order reversed each round, a median per round."""
    from lighteditor.bench import frames

    seen = []

    def fake(renderer, preset, size, n):
        seen.append(preset)
        return [0.001 * len(seen)] * n

    monkeypatch.setattr(frames, "time_frames", fake)
    times = frames.side_by_side({"a": None, "b": None}, {"a": "A", "b": "B"}, (8, 8), 3, 3)
    assert seen == ["A", "B", "B", "A", "A", "B"]
    assert times == {"a": [0.001, 0.004, 0.005], "b": [0.002, 0.003, 0.006]}


def test_suite_leaves_the_seed_out_of_a_scene_it_cannot_draw(gl_ctx, monkeypatch):
    """The shipped luminaires (IES profiles): the seed design draws none of them, so the suite
    times the other strategies there and says the seed is missing (it raised and ended the
    suite, and with it every row already timed)."""
    from lighteditor.bench import suite
    from lighteditor.io.preset_files import load
    from lighteditor.io.resources import shipped_presets

    lum = next(load(p) for p in shipped_presets() if p.stem == "luminaires")
    monkeypatch.setattr(suite, "suite_scenes", lambda quick: [lum])
    rows = suite.run_suite(gl_ctx, (48, 27), frames=1, repeats=1, budgets=(0.9,))
    assert rows and {r.strategy for r in rows} == {"exact", "culled", "windowed"}
    assert all(r.speedup is None and r.ms > 0 for r in rows)
    assert "- (no seed)" in suite.table(rows)
