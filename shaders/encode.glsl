#version 330 core
// Final pass: scale linear radiance by the exposure (u_scale holds 2^exposure_ev, over the
// passes summed in an anti-aliased image), clamp to [0, 1] and apply the output encoding.
// Done here, not with GL_FRAMEBUFFER_SRGB, so the UI can be drawn afterwards. With
// u_clipping, pixels whose 8-bit value clips (a channel at 255 before the clamp) are
// drawn in magenta and black stripes instead (View > Clipping).

#if defined VERTEX_SHADER
#include "include/fullscreen_vs.glsl"

#elif defined FRAGMENT_SHADER
#include "include/encode_srgb.glsl"
uniform sampler2D u_radiance;
uniform ivec2 u_offset;    // window pixel of the viewport's lower-left corner
uniform int u_encoding;    // 0: linear, 1: sRGB
uniform float u_scale;     // 2^exposure_ev, over the passes summed in an anti-aliased image
uniform int u_clipping;    // 1: mark the pixels an 8-bit output clips
uniform vec3 u_upscale;    // xy: the viewport's size in pixels; z: 1 when the image is smaller
                           // (a moving view at reduced resolution): filtered bilinearly
out vec4 f_color;
void main() {
    vec3 r = u_upscale.z > 0.5
        ? texture(u_radiance, (gl_FragCoord.xy - vec2(u_offset)) / u_upscale.xy).rgb
        : texelFetch(u_radiance, ivec2(gl_FragCoord.xy) - u_offset, 0).rgb;
    vec3 e = r * u_scale;
    vec3 c = clamp(e, 0.0, 1.0);
    vec3 enc = u_encoding == 1 ? encode_srgb(c) : c;
    // a channel whose 8-bit value is 255: it rounds up from 254.5 / 255 (the encoding is
    // monotonic, so radiance above that level, clamped or not, lands there), or not a number
    bool clips = any(greaterThanEqual(enc, vec3(254.5 / 255.0))) || any(isnan(e));
    if (u_clipping == 1 && clips) {
        bool stripe = mod(floor((gl_FragCoord.x + gl_FragCoord.y) / 4.0), 2.0) < 1.0;
        enc = stripe ? vec3(1.0, 0.0, 1.0) : vec3(0.0);
    }
    f_color = vec4(enc, 1.0);
}
#endif
