#version 330 core
// Final pass: scale linear radiance by the exposure (u_scale holds 2^exposure_ev, over the
// passes summed in an anti-aliased image), clamp to [0, 1] and apply the output encoding.
// Done here, not with GL_FRAMEBUFFER_SRGB, so the UI can be drawn afterwards. With
// CLIPPING, pixels whose 8-bit value clips (a channel at 255 before the clamp) are
// drawn in magenta and black stripes instead (View > Clipping). With VIEW, the preset's view
// transform (OCIO's GLSL for it, injected below: gpu/view_transform.py) replaces the clamp and
// the encoding: it takes the exposed radiance, unclamped, and gives the display's values.

#if defined VERTEX_SHADER
#include "include/fullscreen_vs.glsl"

#elif defined FRAGMENT_SHADER
#include "include/encode_srgb.glsl"
#if VIEW
#pragma inject
#endif
// Compiled per (UPSCALE, CLIPPING, SRGB, PASSTHROUGH, VIEW) (gpu/passes.py): llvmpipe evaluates both sides of
// a select, so one program each reads the image once and does only its own work.
uniform sampler2D u_radiance;
uniform ivec2 u_offset;    // window pixel of the viewport's lower-left corner
uniform float u_scale;     // 2^exposure_ev, over the passes summed in an anti-aliased image
uniform vec2 u_upscale;    // UPSCALE: the viewport's size in pixels (the image is smaller: a
                           // moving view at reduced resolution, filtered bilinearly)
out vec4 f_color;
void main() {
#if UPSCALE
    vec3 r = texture(u_radiance, (gl_FragCoord.xy - vec2(u_offset)) / u_upscale).rgb;
#if PASSTHROUGH
    // an 8-bit image the Phong pass encoded itself (gpu/direct.py), only enlarged: a moving
    // view's frame, filtered in its encoded values (at rest the exact image is drawn)
    f_color = vec4(r, 1.0);
    return;
#endif
#else
    vec3 r = texelFetch(u_radiance, ivec2(gl_FragCoord.xy) - u_offset, 0).rgb;
#endif
    vec3 e = r * u_scale;
#if VIEW
    vec3 enc = clamp(ocio_view(vec4(max(e, vec3(0.0)), 1.0)).rgb, 0.0, 1.0);
#else
    vec3 c = clamp(e, 0.0, 1.0);
#if SRGB
    vec3 enc = encode_srgb(c);
#else
    vec3 enc = c;
#endif
#endif
#if CLIPPING
    // a channel whose 8-bit value is 255: it rounds up from 254.5 / 255 (the encoding is
    // monotonic, so radiance above that level, clamped or not, lands there), or not a number
    bool clips = any(greaterThanEqual(enc, vec3(254.5 / 255.0))) || any(isnan(e));
    if (clips) {
        bool stripe = mod(floor((gl_FragCoord.x + gl_FragCoord.y) / 4.0), 2.0) < 1.0;
        enc = stripe ? vec3(1.0, 0.0, 1.0) : vec3(0.0);
    }
#endif
    f_color = vec4(enc, 1.0);
}
#endif
