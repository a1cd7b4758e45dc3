"""What presenting a frame costs in a real window (issue 43), apart from drawing it: a pyglet
window of 1280x800 under the X server in $DISPLAY, each frame a clear (finished with glFinish
before the clock starts), then presented three ways, 40 frames each, three rounds: the swap,
glXCopySubBufferMESA of a 360x240 rectangle, and of the whole window (GLX_MESA_copy_sub_buffer,
which Mesa's GLX offers). Prints the medians of the present alone (to its glFinish and pyglet's
event dispatch). Run: Xvfb :79 -screen 0 2000x1300x24 & DISPLAY=:79 python docs/bench/present_probe.py
docs/bench/ui_window.txt has its figures."""

import ctypes
import time

import numpy as np
import pyglet
from pyglet import gl

w = pyglet.window.Window(1280, 800, visible=True, vsync=False)
w.switch_to()
lib = ctypes.CDLL("libGL.so.1")
lib.glXGetProcAddressARB.restype = ctypes.c_void_p
lib.glXGetProcAddressARB.argtypes = [ctypes.c_char_p]
address = lib.glXGetProcAddressARB(b"glXCopySubBufferMESA")
assert address, "no glXCopySubBufferMESA here"
copy = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_ulong, *[ctypes.c_int] * 4)(address)
display = ctypes.cast(w._x_display, ctypes.c_void_p).value
drawable = getattr(w, "_glx_window", None) or w._window
print("renderer:", gl.gl_info.get_renderer())


def frame(rect=None) -> float:
    gl.glClearColor(float(np.random.rand()), 0.2, 0.3, 1.0)
    gl.glClear(gl.GL_COLOR_BUFFER_BIT)
    gl.glFinish()
    t = time.perf_counter()
    if rect:
        copy(display, drawable, *rect)
    else:
        w.flip()
    gl.glFinish()
    w.dispatch_events()
    return (time.perf_counter() - t) * 1e3


for k in range(3):
    swap = [frame() for _ in range(40)]
    part = [frame((400, 300, 360, 240)) for _ in range(40)]
    whole = [frame((0, 0, 1280, 800)) for _ in range(40)]
    print(f"round {k}: swap {np.median(swap):.2f} ms, copy 360x240 {np.median(part):.2f} ms, "
          f"copy whole {np.median(whole):.2f} ms (medians of 40)")
w.close()
