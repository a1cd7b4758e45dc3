"""The desktop editor: ``app`` is the thin moderngl-window shell (main loop, one frame);
``state`` and ``commands`` hold the document and its undo history; ``panel`` is the ImGui
panel; ``actions`` (file actions), ``input`` (keys and mouse), ``navigation`` (orbit, pan,
zoom, framing), ``viewport`` (gizmo drawing, the translate handle, picking lights),
``gizmos`` (gizmo line lists), ``menus``, ``screenshots``, ``files`` (file dialogs),
``progressive`` (anti-aliasing at rest), ``recovery`` (crash recovery), ``timings`` (View >
Timings), ``ui_scale`` (the interface scale: HiDPI), ``layout`` (where the windows go, the
frame's interface) and ``settings``.

May import: ``lighteditor.scene``, ``io`` and ``gpu`` (never ``reference``, ``bench``,
``api`` or ``cli``).
"""
