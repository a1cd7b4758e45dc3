"""Soak: 10,000 random edits through the editor's command layer (EditorState and History,
as the panel, the gizmos and the camera drive them), undo and redo between them.

Checks: undoing everything gives back the opened preset exactly (the same JSON), redoing
everything the final state exactly; the GL objects alive at the end are as many as at the
start, and none was dropped without being released; traced memory stops growing.

The edits run in rounds of 400 (each round opens the preset again, as the user opening a
file would) so that every round's undo-all fits the history's 500-step limit.
"""

from __future__ import annotations

import gc
import math
import random
import shutil
import sys
import time
import tracemalloc
from pathlib import Path

import moderngl
import pytest

from lighteditor.editor.state import EditorState, from_yaw_pitch, order_cones
from lighteditor.scene import presets
from lighteditor.scene.attenuation import OGRE_TABLE
from lighteditor.scene.colour import kelvin_to_linear_srgb
from lighteditor.scene.lights import PointLight

ROOT = Path(__file__).resolve().parent.parent
ROUNDS, EDITS = 25, 400            # 10,000 edits
TRACED = 5                         # rounds under tracemalloc
RENDER_EVERY = 199                 # a small render now and then: GL objects are exercised
GL_TYPES = tuple(getattr(moderngl, n) for n in (
    "Buffer", "Texture", "Texture3D", "TextureArray", "TextureCube", "Framebuffer", "Renderbuffer",
    "VertexArray", "Program", "Sampler", "Query", "ComputeShader") if hasattr(moderngl, n))


def gl_census(renderer) -> tuple[int, int]:
    """(GL objects alive outside the program cache, programs and their VAOs in it). The
    renderer compiles one program per bucket of light counts (three.js's cache key) and
    keeps it: a bounded cache, not a leak; everything else must stay as many as it was."""
    gc.collect()
    live = [o for o in gc.get_objects() if isinstance(o, GL_TYPES)
            and type(getattr(o, "mglo", None)).__name__ != "InvalidObject"]
    cached = {id(p) for p in renderer._programs.values()}
    in_cache = [o for o in live if id(o) in cached
                or (isinstance(o, moderngl.VertexArray) and id(o.program) in cached)]
    return len(live) - len(in_cache), len(in_cache)


def vec(rng: random.Random, lo: float = -8.0, hi: float = 8.0) -> tuple[float, float, float]:
    return (rng.uniform(lo, hi), rng.uniform(lo, hi), rng.uniform(lo, hi))


def colour(rng: random.Random) -> tuple[float, float, float]:
    return (rng.random(), rng.random(), rng.random())


def _positional(st):
    return [i for i, x in enumerate(st.preset.lights) if hasattr(x, "position")]


def _of(st, *types):
    return [i for i, x in enumerate(st.preset.lights) if x.type in types]


def edits():
    """(name, applies(state), do(state, rng)): every kind of edit the editor makes."""
    def pick(idx, rng):
        return rng.choice(idx)

    def add(st, rng):
        st.add_light(rng.choice(["ambient", "directional", "point", "spot"]))

    def remove(st, rng):
        st.remove_light(rng.randrange(len(st.preset.lights)))

    def duplicate(st, rng):
        st.duplicate_light(rng.randrange(len(st.preset.lights)))

    def move(st, rng):
        st.move_light(rng.randrange(len(st.preset.lights)), rng.choice([-1, 1]))

    def solo(st, rng):
        st.toggle_solo(rng.randrange(len(st.preset.lights)))

    def enable(st, rng):
        i = rng.randrange(len(st.preset.lights))
        v = not st.preset.lights[i].enabled
        st.edit("enable light" if v else "disable light").lights[i].enabled = v

    def rename(st, rng):
        i = rng.randrange(len(st.preset.lights))
        name = rng.choice(["key", "fill", "rim", "", "é ∞"])
        st.edit("rename light", f"light{i}.name").lights[i].name = name

    def recolour(st, rng):
        i = rng.randrange(len(st.preset.lights))
        lt = st.edit("light colour", f"light{i}.color").lights[i]
        lt.color, lt.temperature_k = colour(rng), None

    def intensity(st, rng):
        i = rng.randrange(len(st.preset.lights))
        st.edit("light intensity", f"light{i}.intensity").lights[i].intensity = rng.uniform(0, 5)

    def temperature(st, rng):
        i = rng.randrange(len(st.preset.lights))
        k = round(rng.uniform(1000, 40000))
        lt = st.edit("light temperature", f"light{i}.temperature").lights[i]
        lt.color, lt.temperature_k = kelvin_to_linear_srgb(k), float(k)

    def position(st, rng):
        i = pick(_positional(st), rng)
        st.edit("move light", f"light{i}.position").lights[i].position = vec(rng)

    def direction(st, rng):
        i = pick(_of(st, "directional", "spot"), rng)
        if rng.random() < 0.5:
            d = vec(rng, -1, 1)
            d = d if math.hypot(*d) > 1e-3 else (0.0, -1.0, 0.0)
        else:
            d = from_yaw_pitch(rng.uniform(-180, 180), rng.uniform(-89, 89))
        st.edit("light direction", f"light{i}.direction").lights[i].direction = d

    def ogre(st, rng):
        i = pick(_of(st, "point", "spot"), rng)
        r = rng.choice(OGRE_TABLE)
        att = st.edit(f"attenuation Ogre {r.distance}").lights[i].attenuation
        att.constant, att.linear, att.quadratic = r.constant, r.linear, r.quadratic

    def coefficients(st, rng):
        i = pick(_of(st, "point", "spot"), rng)
        att = st.edit("attenuation coefficients", f"light{i}.coefficients").lights[i].attenuation
        att.constant, att.linear, att.quadratic = rng.uniform(0.1, 2), rng.uniform(0, 1), rng.uniform(0, 1)

    def cones(st, rng):
        i = pick(_of(st, "spot"), rng)
        moved = rng.choice(["inner", "outer"])
        lt = st.edit("spot cone", f"light{i}.{moved}").lights[i]
        if moved == "inner":
            a, b = rng.uniform(0, 180), lt.outer_cone_deg
        else:
            a, b = lt.inner_cone_deg, rng.uniform(0, 180)
        lt.inner_cone_deg, lt.outer_cone_deg = order_cones(a, b, moved)

    def shadows(st, rng):
        i = pick(_of(st, "directional", "point", "spot"), rng)
        lt = st.preset.lights[i]
        if hasattr(lt, "cast_shadows"):
            st.edit("cast shadows", f"light{i}.cast_shadows").lights[i].cast_shadows = not lt.cast_shadows

    def material(st, rng):
        which = rng.choice(["diffuse", "specular", "shininess"])
        m = st.edit(f"material {which}", f"material.{which}").material
        if which == "shininess":
            m.shininess = rng.uniform(0.5, 256)
        else:
            setattr(m, which, colour(rng))

    def encoding(st, rng):
        st.edit("output encoding").encoding = rng.choice(["srgb", "linear"])

    def background(st, rng):
        st.edit("background", "background").background = colour(rng)

    def scene(st, rng):
        st.edit("scene").scene = rng.choice(["plane", "showcase"])

    def orbit(st, rng):                       # what Editor.orbit/pan/zoom write
        c = st.preset.camera
        dist = max(1.0, math.dist(c.position, c.target))
        yaw, pitch = rng.uniform(-180, 180), rng.uniform(-80, 80)
        cam = st.edit(rng.choice(["orbit camera", "pan camera", "zoom camera"]), "camera").camera
        off = from_yaw_pitch(yaw, pitch)
        cam.position = tuple(t + dist * rng.uniform(0.5, 1.5) * o for t, o in zip(c.target, off))
        cam.up = (0.0, 1.0, 0.0)

    def close_merge(st, rng):                 # a mouse release ends a drag's merging
        st.history.close()

    some = lambda st: bool(st.preset.lights)           # noqa: E731
    return [
        ("add", lambda st: len(st.preset.lights) < 16, add),
        ("remove", lambda st: len(st.preset.lights) > 1, remove),
        ("duplicate", lambda st: 0 < len(st.preset.lights) < 16, duplicate), ("move", some, move),
        ("solo", some, solo), ("enable", some, enable), ("rename", some, rename), ("colour", some, recolour),
        ("intensity", some, intensity), ("temperature", some, temperature),
        ("position", lambda st: bool(_positional(st)), position),
        ("direction", lambda st: bool(_of(st, "directional", "spot")), direction),
        ("ogre", lambda st: bool(_of(st, "point", "spot")), ogre),
        ("coefficients", lambda st: bool(_of(st, "point", "spot")), coefficients),
        ("cones", lambda st: bool(_of(st, "spot")), cones),
        ("shadows", lambda st: bool(_of(st, "directional", "point", "spot")), shadows),
        ("material", lambda st: True, material), ("encoding", lambda st: True, encoding),
        ("background", lambda st: True, background), ("scene", lambda st: True, scene),
        ("camera", lambda st: True, orbit), ("release", lambda st: True, close_merge),
    ]


@pytest.fixture
def own_renderer(gl_ctx):
    """A renderer on a context of its own: objects other tests drop in the shared context
    (their garbage is collected whenever Python's cycle collector runs) are not counted."""
    from lighteditor.gpu.renderer import Renderer, create_headless_context

    ctx = create_headless_context()
    yield Renderer(ctx)
    gl_ctx.__enter__()                # the shared context is current again for later tests


def test_soak_ten_thousand_edits(own_renderer, tmp_path):
    renderer = own_renderer
    rng = random.Random(11)
    src = tmp_path / "soak.json"
    shutil.copy(ROOT / "presets" / "three_lights.json", src)
    kinds = edits()
    st = EditorState(preset=None)     # type: ignore[arg-type]
    ctx = renderer.ctx
    old_gc_mode = ctx.gc_mode
    ctx.gc_mode = "context_gc"        # a GL object dropped without release() lands in ctx.objects
    ctx.objects.clear()
    used: dict[str, int] = {}
    memory: list[int] = []            # bytes traced at the end of each traced round
    blocks: list[int] = []            # Python's allocated blocks at the end of every round
    t0 = time.perf_counter()
    timing = {"render": 0.0, "undo/redo all": 0.0}
    try:
        def render():
            t = time.perf_counter()
            for scene in ("plane", "showcase"):
                view = st.render_preset()
                view.scene = scene
                renderer.render_image(view, (32, 24))
            timing["render"] += time.perf_counter() - t

        assert st.open(src)
        render()                      # warm: programs, scenes and targets exist, and the
        many = st.preset.copy()       # light-list textures the culled path makes on first use
        many.lights += [PointLight(position=(float(i), 1.0, 0.0)) for i in range(12)]
        for scene in ("plane", "showcase"):
            many.scene = scene
            renderer.render_image(many, (32, 24))
        gl_start, cache_start = gl_census(renderer)
        for r in range(ROUNDS):
            if r == ROUNDS - TRACED:
                tracemalloc.start()           # (5x slower allocations: the last rounds only)
            assert st.open(src)
            opened = presets.dumps(st.preset)
            for n in range(EDITS):
                if rng.random() < 0.2 and st.history.can_undo():
                    for _ in range(rng.randint(1, 3)):
                        st.undo()
                if rng.random() < 0.1 and st.history.can_redo():
                    st.redo()
                name, applies, do = rng.choice(kinds)
                while not applies(st):
                    name, applies, do = rng.choice(kinds)
                do(st, rng)
                used[name] = used.get(name, 0) + 1
                if n % RENDER_EVERY == 0:
                    render()
            final = presets.dumps(st.preset)            # every state is a valid preset
            t = time.perf_counter()
            while st.history.can_undo():
                st.undo()
            assert presets.dumps(st.preset) == opened, f"round {r}: undo-all is not the opened preset"
            while st.history.can_redo():
                st.redo()
            assert presets.dumps(st.preset) == final, f"round {r}: redo-all is not the final state"
            timing["undo/redo all"] += time.perf_counter() - t
            st.history.reset()                          # what remains now would be a leak
            gc.collect()
            blocks.append(sys.getallocatedblocks())
            if tracemalloc.is_tracing():
                memory.append(tracemalloc.get_traced_memory()[0])
        render()
        gl_end, cache_end = gl_census(renderer)
        # (released objects that are then dropped are queued too, as InvalidObject: not leaks)
        dropped = sum(1 for o in ctx.objects if type(o).__name__ != "InvalidObject")
    finally:
        tracemalloc.stop()
        ctx.gc_mode = old_gc_mode
        for o in ctx.objects:
            if type(o).__name__ != "InvalidObject":
                o.release()
        ctx.objects.clear()
    seconds = time.perf_counter() - t0
    growth = memory[-1] - memory[1]
    block_growth = blocks[-1] - blocks[len(blocks) // 2]
    parts = ", ".join(f"{k} {v:.1f} s" for k, v in timing.items())
    print(f"\n{ROUNDS * EDITS} edits in {seconds:.1f} s ({parts}); GL objects {gl_start} -> {gl_end} (program cache "
          f"{cache_start} -> {cache_end}), dropped unreleased {dropped}; traced memory after rounds (KiB): "
          f"{[m // 1024 for m in memory]}; allocated blocks {blocks[0]} -> {blocks[len(blocks) // 2]} "
          f"-> {blocks[-1]}")
    assert sum(used.values()) == ROUNDS * EDITS and len(used) == len(kinds), used   # every kind ran
    assert gl_end == gl_start and dropped == 0
    assert growth < 64 * 1024, f"traced memory grew {growth / 1024:.0f} KiB over the last rounds"
    assert block_growth < 5_000, f"{block_growth} more Python blocks after the second half"
