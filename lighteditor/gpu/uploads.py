"""Lights and light lists on the GPU: packed light records into uniform blocks (or, beyond
a block's capacity, into float textures, one vec4 field a texel) and the culled per-piece
lists into int textures, TEX_WIDTH texels a row; binding them for a draw."""

from __future__ import annotations

import moderngl
import numpy as np

from .packing import DTYPES, PackedLights, bucket
from .programs import TEX_WIDTH, set_uniform

__all__ = ["KINDS", "LightUploads"]

KINDS = ("directional", "point", "spot", "area")   # block bindings 0, 1, 2, 3
# the texture units of the light textures (8 is the model's texels: gpu/surfaces.py's TEXELS_UNIT)
LIGHT_UNITS = {"directional": 5, "point": 6, "spot": 7, "area": 9}
IES_UNIT = 15                                 # the IES profiles' table (gpu/profiles.py)
_COUNT = {"directional": "u_num_dir", "point": "u_num_point", "spot": "u_num_spot", "area": "u_num_area"}
_TEXTURE = {"directional": "u_dir_tex", "point": "u_point_tex", "spot": "u_spot_tex", "area": "u_area_tex"}


class LightUploads:
    """The uniform blocks and textures one renderer draws its lights from."""

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self.ubos = {k: ctx.buffer(reserve=16) for k in DTYPES}
        self.textures: dict[str, moderngl.Texture] = {}
        self.light_textures = False   # the lights last uploaded are in textures (beyond the block cap)
        self.area_base = 0            # the table's texel where the lights with a size's table starts
        self._ies = b""               # the IES table last uploaded
        self.ies_mode = 0             # its shaders' IES define (gpu/profiles.py)

    def max_lights(self, kind: str) -> int:
        """Most lights of one type the GPU's uniform blocks hold (power-of-two capacity)."""
        n = self.ctx.info["GL_MAX_UNIFORM_BLOCK_SIZE"] // DTYPES[kind].itemsize
        return 1 << (n.bit_length() - 1)

    def upload(self, packed: PackedLights) -> int:
        """Upload every type's records; returns the number of uploads made."""
        uploads = self.upload_profiles(packed.ies)
        self.ies_mode = packed.ies_mode
        self.light_textures = any(packed.counts[k] > self.max_lights(k) for k in DTYPES)   # (area_kinds: no record)
        area = np.zeros(0, DTYPES["area"]) if packed.area is None else packed.area
        for kind, arr in (("directional", packed.directional), ("point", packed.point),
                          ("spot", packed.spot), ("area", area)):
            if self.light_textures:     # records one vec4 field a texel: no uniform-block cap
                self.upload_rows(f"lights_{kind}", np.ascontiguousarray(arr).view(np.float32).reshape(-1, 4),
                                 4, "f4")
                uploads += 1
                continue
            cap = bucket(len(arr))
            if cap == 0:
                continue
            data = np.zeros(cap, DTYPES[kind])
            data[: len(arr)] = arr
            buf = self.ubos[kind]
            if buf.size != data.nbytes:
                buf.orphan(data.nbytes)
            buf.write(data.tobytes())
            uploads += 1
        return uploads

    def upload_profiles(self, table: np.ndarray | None) -> int:
        """The IES table (written again only when it changed); the number of uploads made."""
        table = np.zeros((1, 4), np.float32) if table is None else table
        data = table.tobytes()
        if "ies" in self.textures and data == self._ies:
            return 0
        self.upload_rows("ies", table.reshape(-1, 4), 4, "f4")
        self._ies = data
        return 1

    def bind_profiles(self, prog: moderngl.Program) -> None:
        if "ies" not in self.textures:
            self.upload_profiles(None)
        self.textures["ies"].use(IES_UNIT)
        set_uniform(prog, "u_ies", IES_UNIT)

    def upload_lists(self, table: np.ndarray, index: np.ndarray, area: np.ndarray | None = None) -> None:
        """The per-piece (offset, count) table, the light indices it points into and, with
        lights with a size, their table (gpu/frame_setup.area_table) after it in the same texture
        (from texel ``area_base``)."""
        self.area_base = len(table)
        self.upload_rows("table", table if area is None else np.concatenate([table, area]), 4)
        self.upload_rows("index", index, 1)

    def upload_rows(self, name: str, data: np.ndarray, components: int, dtype: str = "i4") -> None:
        """``data`` as a texture of ``components`` channels, TEX_WIDTH texels a row (int32
        light lists, or float32 light records one vec4 field a texel), kept under ``name``."""
        rows = max(1, -(-len(data) // TEX_WIDTH))
        flat = np.zeros((rows * TEX_WIDTH, components), np.dtype(dtype))
        flat[: len(data)] = data.reshape(len(data), components)
        tex = self.textures.get(name)
        if tex is None or tex.size != (TEX_WIDTH, rows):
            if tex is not None:
                tex.release()
            tex = self.ctx.texture((TEX_WIDTH, rows), components, dtype=dtype)
            tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
            self.textures[name] = tex
        tex.write(flat.tobytes())

    def bind_lights(self, prog: moderngl.Program, packed: PackedLights) -> None:
        self.bind_profiles(prog)
        for binding, kind in enumerate(KINDS):
            n = packed.counts[kind]
            if n:
                set_uniform(prog, _COUNT[kind], n)
                if kind == "area":
                    set_uniform(prog, "u_area_counts", packed.area_counts)
                if self.light_textures:
                    self.textures[f"lights_{kind}"].use(LIGHT_UNITS[kind])
                    set_uniform(prog, _TEXTURE[kind], LIGHT_UNITS[kind])
                else:
                    self.ubos[kind].bind_to_uniform_block(binding)

    def bind_lists(self, prog: moderngl.Program) -> None:
        self.textures["table"].use(1)
        self.textures["index"].use(2)
        set_uniform(prog, "u_table", 1)
        set_uniform(prog, "u_index", 2)
        set_uniform(prog, "u_area_base", self.area_base)
