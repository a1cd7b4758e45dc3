#version 330 core
// Final pass: clamp linear radiance to [0, 1] and apply the output encoding.
// Done here, not with GL_FRAMEBUFFER_SRGB, so the UI can be drawn afterwards.

#if defined VERTEX_SHADER
#include "include/fullscreen_vs.glsl"

#elif defined FRAGMENT_SHADER
#include "include/encode_srgb.glsl"
uniform sampler2D u_radiance;
uniform ivec2 u_offset;    // window pixel of the viewport's lower-left corner
uniform int u_encoding;    // 0: linear, 1: sRGB
uniform float u_scale;     // 1, or 1 / the passes summed in an anti-aliased image
uniform vec3 u_upscale;    // xy: the viewport's size in pixels; z: 1 when the image is smaller
                           // (a moving view at reduced resolution): filtered bilinearly
out vec4 f_color;
void main() {
    vec3 r = u_upscale.z > 0.5
        ? texture(u_radiance, (gl_FragCoord.xy - vec2(u_offset)) / u_upscale.xy).rgb
        : texelFetch(u_radiance, ivec2(gl_FragCoord.xy) - u_offset, 0).rgb;
    vec3 c = clamp(r * u_scale, 0.0, 1.0);
    f_color = vec4(u_encoding == 1 ? encode_srgb(c) : c, 1.0);
}
#endif
