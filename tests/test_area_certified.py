"""The certified bound of a light with a size (shaders/include/area.glsl: ``ring_terms``,
``tube_terms``, ``nested``, ``certifies``) on the GPU, in float32, against the float64
reference's quadrature over the light's surface (reference/area_lights.py), one point at a
time: a disk's, a cap's and a tube's polygons inside and outside the shape are refined until
their bracket certifies the drawn value within AREA_TOL (4e-3) of it, less than half an 8-bit
step (4.46e-3 of a value at worst), but for a floor of a millionth of the light's facing value.
At random points around each light (0.05 to 4 of its size from it, its horizon cutting it
often, narrow and wide lobes, integer and non-integer exponents) every point is certified, and
the reference, where it has converged, lies within the bound; the first polygons alone (16
edges, a tube's arcs 4 steps) would leave many points uncertified."""

from __future__ import annotations

import numpy as np
import pytest

from lighteditor.gpu.packing import pack_area
from lighteditor.io.resources import data_dir
from lighteditor.reference.area_lights import area_light, extent
from lighteditor.scene.area_lights import DiskLight, RectLight, SphereLight, TubeLight, frame, radiance
from tests.gpu_rows import glsl_function, program, run_rows

pytestmark = pytest.mark.once       # numerics alike on every Python: .ci/run's first only (conftest.py)

AREA_TOL = 4e-3
HALF_STEP = 0.5 / (255 * 1.055 / 2.4)     # relative: c sRGB'(c) is at most 1.055 / 2.4 (at c = 1)


def _include(name: str) -> str:
    return (data_dir("shaders") / "include" / name).read_text(encoding="utf-8")


def _area_source(first_edges: bool) -> str:
    """area.glsl up to its light loop (which needs the light blocks); with ``first_edges``, the
    refinement stopped at its first polygons (what certifying them alone would give)."""
    src = _include("area.glsl")
    src = src[:src.index("bool area_spec()")]
    if first_edges:
        assert src.count("for (int level = 0; level < 3; ++level)") == 2
        src = src.replace("for (int level = 0; level < 3; ++level)", "for (int level = 0; level < 1; ++level)")
    return src


HEAD = """#version 330
struct AreaLight { vec4 position; vec4 color; vec4 a; vec4 b; };
vec3 g_kd;
vec3 g_ks;
float g_shininess;
"""

MAIN = """
uniform vec4 u_light[4];
uniform vec3 u_kd;
uniform vec3 u_ks;
uniform float u_s;
uniform sampler2D u_in;
layout(location = 0) out vec4 o_terms;
layout(location = 1) out vec4 o_flags;
void main() {
    int i = int(gl_FragCoord.x);
    vec3 P = texelFetch(u_in, ivec2(i, 0), 0).xyz;
    vec3 N = texelFetch(u_in, ivec2(i, 1), 0).xyz;
    vec3 V = texelFetch(u_in, ivec2(i, 2), 0).xyz;
    g_kd = u_kd;
    g_ks = u_ks;
    g_shininess = u_s;
    AreaLight l = AreaLight(u_light[0], u_light[1], u_light[2], u_light[3]);
    vec3 R = reflect(-V, N);
    bool spec = max(max(u_ks.r, u_ks.g), u_ks.b) > 0.0;
    int kind = int(l.position.w + 0.5);
    vec2 t = kind == 0 ? rect_terms(l, P, N, R, u_s, spec) : kind == 1 ? disk_terms(l, P, N, R, u_s, spec)
           : kind == 2 ? sphere_terms(l, P, N, R, u_s, spec) : tube_terms(l, P, N, R, u_s, spec);
    o_terms = vec4(t, g_err);
    o_flags = vec4(g_certified ? 1.0 : 0.0, 0.0, 0.0, 1.0);
}
"""


def run_light(ctx, prog, light, P, N, V, kd, ks, s):
    """``prog`` (HEAD + area.glsl + MAIN) at points P with normals N and views V:
    (tau_1, tau_s, err_1, err_s) per point and whether each is certified."""
    rec = pack_area([light], (0.0, 0.0, 0.0))[0]
    rows = np.zeros((3, len(P), 4), np.float32)
    rows[0, :, :3], rows[1, :, :3], rows[2, :, :3] = P, N, V
    record = np.concatenate([rec["position"], rec["color"], rec["a"], rec["b"]]).astype("f4").tobytes()
    terms, flags = run_rows(ctx, prog, rows, outputs=2, u_light=record, u_kd=tuple(kd), u_ks=tuple(ks), u_s=float(s))
    return terms, flags[:, 0] > 0.5


@pytest.fixture(scope="module")
def gpu_terms(gl_ctx):
    progs = {}

    def run(light, P, N, V, kd, ks, s, first_edges=False):
        """(tau_1, tau_s, err_1, err_s) per point and whether each is certified."""
        if first_edges not in progs:
            progs[first_edges] = program(gl_ctx, HEAD + glsl_function(_include("light_terms.glsl"), "spot_factor")
                                         + _area_source(first_edges) + MAIN)
        return run_light(gl_ctx, progs[first_edges], light, P, N, V, kd, ks, s)

    yield run
    for prog in progs.values():
        prog.release()


def _points(light, n: int, seed: int):
    """``n`` points around ``light`` (at 0.05 to 4 of its size from its surface), each with a
    normal that sees at least part of it or cuts it (so the horizon straddles it often) and a
    random view."""
    rng = np.random.default_rng(seed)
    size = max(getattr(light, "radius", 0.0), 0.5 * getattr(light, "width", 0.0), 0.5 * getattr(light, "length", 0.0))
    c = np.asarray(light.position, dtype=np.float64)
    dirs = rng.normal(size=(n, 3))
    dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
    if light.type in ("rect", "disk"):       # in front of the emitting side (-Z of its frame: its direction)
        d = np.asarray(light.direction, dtype=np.float64)
        d /= np.linalg.norm(d)
        dirs = np.where((dirs @ d)[:, None] < 0.0, -dirs, dirs)
    dist = size * (1.0 + np.exp(rng.uniform(np.log(0.05), np.log(4.0), n)))
    if light.type == "tube":
        dist = dist + light.radius
    P = c + dirs * dist[:, None]
    to = (c - P) / np.linalg.norm(c - P, axis=1, keepdims=True)
    N = to + rng.normal(size=(n, 3)) * rng.uniform(0.2, 1.6, (n, 1))
    N /= np.linalg.norm(N, axis=1, keepdims=True)
    V = rng.normal(size=(n, 3))
    V = np.where((np.sum(V * N, axis=1) < 0.0)[:, None], -V, V)
    V /= np.linalg.norm(V, axis=1, keepdims=True)
    return P, N, V


LIGHTS = {
    "disk": DiskLight(position=(0.0, 1.0, 0.0), direction=(0.3, -1.0, 0.1), radius=0.6),
    "sphere": SphereLight(position=(0.0, 1.0, 0.0), radius=0.5),
    "tube": TubeLight(position=(0.0, 1.0, 0.0), direction=(1.0, 0.2, 0.1), length=2.0, radius=0.15),
    "rect": RectLight(position=(0.0, 1.0, 0.0), direction=(0.0, -1.0, -0.3), width=1.5, height=0.6),
}


def _floor(light, P) -> np.ndarray:
    """area.glsl's area_floor: 2e-6 pi sin^2 of the light's bounding cone from each point (a
    tube's ball as the shader takes it: half its length plus its radius)."""
    e = 0.5 * light.length + light.radius if light.type == "tube" else extent(light)
    q = np.minimum(e * e / np.sum((P - np.asarray(light.position)) ** 2, axis=1), 1.0)
    return 2e-6 * np.pi * q


@pytest.mark.parametrize("s", [1.0, 1.5, 2.0, 7.5, 64.0, 300.0])
@pytest.mark.parametrize("kind", sorted(LIGHTS))
def test_every_point_is_certified(gpu_terms, kind, s):
    """Within AREA_TOL of the value (less than half an 8-bit step) but for the floor. Below s = 2
    a non-integer exponent's bracket may be wider than polygons can help where the specular
    outweighs the diffuse (docs/lighting-model.md): there, all but one point in a hundred."""
    light = LIGHTS[kind]
    P, N, V = _points(light, 300, seed=int(s * 10) + len(kind))
    terms, ok = gpu_terms(light, P, N, V, (0.6, 0.6, 0.6), (0.4, 0.4, 0.4), s)
    if s < 2.0 and s != int(s):
        assert ok.mean() >= 0.99, (kind, s, int((~ok).sum()))
        P, terms = P[ok], terms[ok]
    else:
        assert ok.all(), (kind, s, int((~ok).sum()))
    got, err = terms[:, :2], terms[:, 2:]
    bound = 0.6 * err[:, 0] + 0.4 * err[:, 1]
    least = 0.6 * (got[:, 0] - err[:, 0]) + 0.4 * (got[:, 1] - err[:, 1])
    assert AREA_TOL < HALF_STEP
    assert (bound <= AREA_TOL * least + _floor(light, P) * (1 + 1e-3)).all()


@pytest.mark.parametrize("s", [2.0, 7.5, 64.0])
@pytest.mark.parametrize("kind", sorted(LIGHTS))
def test_the_reference_lies_inside_the_certified_bound(gpu_terms, kind, s):
    """The reference (tau_1 in red, tau_s in green under a white light), where it has converged
    (96 and 192 panels a side within 1e-4; near the light it needs more), is within the bound
    (and the floor, and its own error)."""
    light = LIGHTS[kind]
    P, N, V = _points(light, 30, seed=int(s * 10) + len(kind) + 1)
    terms, _ = gpu_terms(light, P, N, V, (0.6, 0.6, 0.6), (0.4, 0.4, 0.4), s)
    got, err = terms[:, :2], terms[:, 2:]
    le = float(radiance(light)[0])
    coarse, fine = (area_light(light, P, N, V, (1, 0, 0), (0, 1, 0), s, panels=k)[:, :2] / le for k in (96, 192))
    converged = (np.abs(coarse - fine) <= 1e-4 * fine + 1e-9).all(axis=1)
    assert converged.mean() >= 0.6, (kind, s, float(converged.mean()))
    ref = fine[converged]
    slack = 1e-4 * ref + _floor(light, P)[converged, None]
    over = np.abs(got[converged] - ref) - err[converged] - slack
    assert (over <= 0.0).all(), (kind, s, float(over.max()))


@pytest.mark.parametrize("kind", ["disk", "sphere", "tube"])
def test_the_first_polygons_alone_would_not_certify(gpu_terms, kind):
    """Refinement matters: stopped at the first polygons, many points are not certified (and
    with it, every one is: the test above)."""
    light = LIGHTS[kind]
    P, N, V = _points(light, 400 if kind == "sphere" else 80, seed=3)
    if kind == "sphere":          # its polygons draw only the specular of a cap its horizon cuts
        c = np.asarray(light.position) - P
        d = np.linalg.norm(c, axis=1)
        cut = np.sum(N * c, axis=1) / d < light.radius / d
        P, N, V = P[cut], N[cut], V[cut]
    kd, ks = (0.05, 0.05, 0.05), (1.0, 1.0, 1.0)      # a glossy surface: the specular counts
    _, first = gpu_terms(light, P, N, V, kd, ks, 7.5, first_edges=True)
    _, refined = gpu_terms(light, P, N, V, kd, ks, 7.5)
    assert refined.all()
    assert (~first).mean() > 0.2, (kind, float((~first).mean()))


@pytest.mark.parametrize("gap", [1e-2, 1e-3])
def test_a_disk_nearly_touching_its_rim(gpu_terms, gap):
    """Points ``gap`` of the radius from a disk's rim (its polygons' vertices crowd there, but
    never so far apart opposite that the outer polygon breaks): at a hundredth every one is
    certified; at a thousandth 128 edges may not suffice (their spacing there is about the
    distance) and the bracket says so. (The reference's panels do not converge this near.)"""
    light = LIGHTS["disk"]
    t, b, d = frame(light)
    c = np.asarray(light.position)
    rng = np.random.default_rng(11)
    phi = rng.uniform(0.0, 2 * np.pi, 12)
    rim = c + light.radius * (np.cos(phi)[:, None] * t + np.sin(phi)[:, None] * b)
    P = rim + gap * light.radius * (d + rng.normal(size=(12, 3)) * 0.3)
    P = P[((P - c) @ d) > 0.0]
    N = np.tile(-d, (len(P), 1)) + rng.normal(size=(len(P), 3)) * 0.5
    N /= np.linalg.norm(N, axis=1, keepdims=True)
    V = np.tile(d, (len(P), 1))
    terms, ok = gpu_terms(light, P, N, V, (0.6, 0.6, 0.6), (0.4, 0.4, 0.4), 7.5)
    assert ok.all() if gap >= 1e-2 else ok.mean() >= 0.5, int((~ok).sum())
    got, err = terms[:, :2], terms[:, 2:]
    assert np.isfinite(terms).all() and (err >= 0.0).all() and (got >= 0.0).all()
