"""The seed course's design, kept as the baseline every figure is compared with (``bench
--strategy seed``): one Light struct array and one loop with a branch on the type, drawn as
lean as the deck draws it: one pass straight into an 8-bit framebuffer (``draw_lean``)."""

from __future__ import annotations

import moderngl
from moderngl_window import geometry

from ..scene import camera as cam
from ..scene.area_lights import drawn_with_size
from ..scene.lighting import cone_cosines
from ..scene.lights import AmbientLight, DirectionalLight, PointLight, Preset, SpotLight
from .context import RenderError
from .direct import encoded_background
from .packing import bucket
from .programs import make_program, set_uniform, write_matrix

__all__ = ["SeedRenderer"]


class SeedRenderer:
    """The seed course's design, kept as the baseline every figure is compared with: one
    Light struct array, one loop over every light with a branch on its type, and every
    uniform set by name, field by field, each frame. Same lighting model (exact)."""

    COMPONENTS_PER_LIGHT = 20   # int + 3 vec3 + 5 floats, each vec3 rounded up to 4

    @classmethod
    def max_lights(cls, ctx: moderngl.Context) -> int:
        """Most lights the course's uniform array holds here (power of two), from the GL limit."""
        n = max(1, (ctx.info["GL_MAX_FRAGMENT_UNIFORM_COMPONENTS"] - 64) // cls.COMPONENTS_PER_LIGHT)
        return 1 << (n.bit_length() - 1)

    def __init__(self, owner) -> None:
        self.owner = owner
        self.ctx = owner.ctx
        self._programs: dict[tuple[int, int], moderngl.Program] = {}
        self._sphere = None
        self._lean: moderngl.Framebuffer | None = None

    def program(self, n: int, encode_out: int = 0) -> moderngl.Program:
        """The program for ``n`` lights; ``encode_out`` (1 linear, 2 sRGB): it writes the
        encoded 8 bits itself, as the deck's shader writes its framebuffer (0: linear radiance)."""
        most = self.max_lights(self.ctx)
        if n > most:
            raise RenderError(f"{n} lights: the seed design holds at most {most} here "
                              f"(GL_MAX_FRAGMENT_UNIFORM_COMPONENTS = "
                              f"{self.ctx.info['GL_MAX_FRAGMENT_UNIFORM_COMPONENTS']})")
        cap = max(1, bucket(n))
        prog = self._programs.get((cap, encode_out))
        if prog is None:
            prog = make_program(self.ctx, "seed.glsl", {"MAX_LIGHTS": cap, "ENCODE_OUT": encode_out})
            self._programs[(cap, encode_out)] = prog
            self.owner.stats.compiles += 1
        return prog

    def set_uniforms(self, prog: moderngl.Program, preset: Preset) -> int:
        """Every light's every field by name, as the course's setMaterialUniforms does."""
        lights = [x for x in preset.lights if x.enabled]
        shaped = next((x for x in lights if getattr(x, "ies", None)), None)
        if shaped is not None:
            raise RenderError(f"light {shaped.name or preset.lights.index(shaped)}: an IES profile; the seed design "
                              "draws none (use the exact or culled strategy)")
        smooth = next((x for x in lights if getattr(x, "cone_falloff", "linear") != "linear"), None)
        if smooth is not None:
            raise RenderError(f"light {smooth.name or preset.lights.index(smooth)}: a smooth (Blender) cone edge; the "
                              "seed design draws its linear one only (use the exact or culled strategy)")
        sized = next((x for x in lights if drawn_with_size(x)), None)
        if sized is not None:
            raise RenderError(f"light {sized.name or preset.lights.index(sized)}: a {sized.type} light; the seed design "
                              "draws lights without a size only (use the exact or culled strategy)")
        for i, light in enumerate(lights):
            name = f"u_lights[{i}]"
            kind = {AmbientLight: 0, DirectionalLight: 1, PointLight: 2, SpotLight: 3}[type(light)]
            set_uniform(prog, f"{name}.type", kind)
            set_uniform(prog, f"{name}.color", tuple(float(c) * light.intensity for c in light.color))
            if isinstance(light, (PointLight, SpotLight)):
                set_uniform(prog, f"{name}.position", tuple(float(v) for v in light.position))
                a = light.attenuation
                set_uniform(prog, f"{name}.constant", float(a.constant))
                set_uniform(prog, f"{name}.linear", float(a.linear))
                set_uniform(prog, f"{name}.quadratic", float(a.quadratic))
            if isinstance(light, (DirectionalLight, SpotLight)):
                set_uniform(prog, f"{name}.direction", tuple(float(v) for v in light.direction))
            if isinstance(light, SpotLight):
                ci, co, _ = cone_cosines(light.inner_cone_deg, light.outer_cone_deg)
                set_uniform(prog, f"{name}.cos_inner", float(ci))
                set_uniform(prog, f"{name}.cos_outer", float(co))
        set_uniform(prog, "u_num_lights", len(lights))
        return len(lights)

    def draw(self, preset: Preset, size: tuple[int, int]) -> moderngl.Texture:
        """The linear radiance into the renderer's float target (for anti-aliasing's passes
        and float readback; a frame shown is drawn by ``draw_lean``)."""
        tex, _, fbo = self.owner._radiance_target(size)
        self._draw(preset, size, fbo, self.program(sum(1 for x in preset.lights if x.enabled)), preset.background)
        return tex

    def draw_lean(self, preset: Preset, size: tuple[int, int]) -> moderngl.Framebuffer:
        """The frame as the deck draws it: one pass straight into an 8-bit framebuffer (with
        depth), its encoding in the shader: no float target, no encode pass. Returns it."""
        if self._lean is None or tuple(self._lean.size) != tuple(size):
            if self._lean is not None:
                for obj in (*self._lean.color_attachments, self._lean.depth_attachment, self._lean):
                    obj.release()
            self._lean = self.ctx.framebuffer(color_attachments=[self.ctx.texture(size, 4)],
                                              depth_attachment=self.ctx.depth_renderbuffer(size))
        scale = 2.0 ** preset.exposure_ev
        prog = self.program(sum(1 for x in preset.lights if x.enabled), 2 if preset.encoding == "srgb" else 1)
        set_uniform(prog, "u_out_scale", scale)
        self._draw(preset, size, self._lean, prog, encoded_background(preset.background, scale, preset.encoding))
        return self._lean

    def _draw(self, preset: Preset, size, fbo: moderngl.Framebuffer, prog, bg) -> None:
        owner = self.owner
        self.set_uniforms(prog, preset)
        owner.stats.packs += 1
        owner.clock.mark("pack")
        fbo.use()
        fbo.clear(bg[0], bg[1], bg[2], 1.0, depth=1.0)
        self.ctx.enable_only(moderngl.DEPTH_TEST)
        m = preset.material
        set_uniform(prog, "u_kd", tuple(m.diffuse))
        set_uniform(prog, "u_ks", tuple(m.specular))
        set_uniform(prog, "u_shininess", float(m.shininess))
        set_uniform(prog, "u_eye", tuple(float(v) for v in preset.camera.position))
        # the course works in world space: model matrix as is, world-to-clip view
        world_to_clip = cam.scene_view_proj(preset.camera, size[0] / size[1], (0.0, 0.0, 0.0))
        for item in owner.scene_parts(preset).items:
            vao, model = item.vao, item.model
            if item.sphere is not None:      # the course draws tessellated spheres
                if self._sphere is None:
                    self._sphere = geometry.sphere(radius=1.0, sectors=64, rings=32, uvs=False)
                vao = self._sphere
                model = cam.scale((item.sphere[1],) * 3) @ cam.translation(item.sphere[0])
            write_matrix(prog, "u_model", model)
            write_matrix(prog, "u_normal_matrix", cam.normal_matrix(model))
            write_matrix(prog, "u_view_proj", world_to_clip)
            vao.render(prog)
        owner.stats.frames += 1
        owner.clock.mark("phong")
