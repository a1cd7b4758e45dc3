#version 330 core
// Light complexity (gpu/complexity.py): a count per pixel (the lights the Phong pass shaded
// there, or the lights that visibly change it) in false colour, 0 to u_top over the colormap's
// keys, evenly spaced and interpolated linearly between them as ImPlot draws its scale.

#if defined VERTEX_SHADER
#include "include/fullscreen_vs.glsl"

#elif defined FRAGMENT_SHADER
uniform sampler2D u_counts;    // r: the count; any size (read at the pixel's place, nearest)
uniform sampler2D u_cmap;      // the colormap's keys, a row of texels
uniform ivec4 u_viewport;      // x, y, w, h in window pixels
uniform float u_top;           // the count drawn in the colormap's last key
out vec4 f_color;
void main() {
    vec2 uv = (gl_FragCoord.xy - vec2(u_viewport.xy)) / vec2(u_viewport.zw);
    float n = texture(u_counts, uv).r;
    float keys = float(textureSize(u_cmap, 0).x);
    float t = clamp(n / max(u_top, 1e-6), 0.0, 1.0);
    f_color = vec4(texture(u_cmap, vec2((t * (keys - 1.0) + 0.5) / keys, 0.5)).rgb, 1.0);
}
#endif
