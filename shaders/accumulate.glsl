#version 330 core
// Anti-aliasing: add one pass's radiance, clamped to [0, u_clamp_max] (1 / 2^exposure_ev:
// where the exposed 8-bit value clips; unbounded for linear HDR output), into the
// accumulation target (additive blending). The encode pass scales the sum to the mean.

#if defined VERTEX_SHADER
#include "include/fullscreen_vs.glsl"

#elif defined FRAGMENT_SHADER
uniform sampler2D u_radiance;
uniform float u_clamp_max;
out vec4 f_color;
void main() {
    vec3 c = clamp(texelFetch(u_radiance, ivec2(gl_FragCoord.xy), 0).rgb, 0.0, u_clamp_max);
    f_color = vec4(c, 1.0);
}
#endif
