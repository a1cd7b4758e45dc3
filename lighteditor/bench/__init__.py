"""Benchmarks: run time against error for every rendering strategy.

Every figure comes from running: frames are timed with a wall clock around
``ctx.finish()`` (GL timer queries read wrong on llvmpipe), after a warm-up, with
several repeats, and reported as medians. Each timed frame does what the editor does
after an edit: one light changes, then re-pack (and re-cull), upload, draw, encode.
One module per benchmark, this file only re-exporting them: ``suite`` (every strategy and
budget on every scene), ``scaling`` (frame time against the number of lights), ``upload``
(packing against the seed's uniforms), ``precision`` (error against the camera's distance),
``aa`` (jittered passes against MSAA), ``drag`` (dragging one light), ``model`` (opening a
user's model), ``orbit`` (navigating with adaptive resolution), ``profiles`` (what an IES
profile costs), ``complexity`` (lights shaded against lights visible); what they share:
``frames`` (timing edit frames), ``errors`` (against the reference), ``scenes``.

May import: ``scene``, ``io``, ``gpu``, ``reference`` (the error fields) and ``placement``;
never ``editor`` or ``api`` (``orbit`` moves the camera as editor/navigation.py does, with
its own few lines).
"""

from __future__ import annotations

from .aa import run_aa
from .drag import drag_step, run_drag
from .errors import ErrorStats, error_stats
from .frames import median, nudge, nudge_camera, time_frames
from .precision import precision_scene, run_precision
from .scaling import EVERYWHERE_MOST, SCALING_COUNTS, plot_scaling, run_scaling, seed_max_lights
from .scenes import drag_light_index, few_lights, generated_scene, only_light, suite_scenes
from .suite import BUDGETS, Row, plot_suite, run_suite, table
from .upload import run_upload_cost

__all__ = ["BUDGETS", "EVERYWHERE_MOST", "ErrorStats", "Row", "SCALING_COUNTS", "drag_light_index",
           "drag_step", "error_stats", "few_lights", "generated_scene", "median", "nudge", "nudge_camera",
           "only_light", "plot_scaling", "plot_suite", "precision_scene", "run_aa", "run_drag", "run_precision",
           "run_scaling", "run_suite", "run_upload_cost", "seed_max_lights", "suite_scenes", "table",
           "time_frames"]
