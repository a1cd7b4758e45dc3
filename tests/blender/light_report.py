"""What Blender's scripts here (roundtrip.py, usd_roundtrip.py) report of a light, as Blender
holds it: kind, world location, direction (-Z), colour, energy, a spot's size and blend.
Imported from the script's own folder (Blender's Python puts it first on sys.path)."""

from mathutils import Vector


def light_record(ob) -> dict:
    lamp = ob.data
    m = ob.matrix_world
    fwd = (m.to_3x3() @ Vector((0.0, 0.0, -1.0))).normalized()
    rec = {"type": lamp.type, "location": list(m.translation), "direction": list(fwd),
           "color": list(lamp.color), "energy": lamp.energy}
    if lamp.type == "SPOT":
        rec["spot_size"] = lamp.spot_size
        rec["spot_blend"] = lamp.spot_blend
    return rec
