#version 330 core
// Incremental relighting (lighteditor/gpu/relight.py): C = B + the one edited light, per pixel
// of the scissor, from the deep framebuffer that the pass of all the other lights (B)
// wrote: P, N, kd, ks and the exponent, and the surface's ids. The light is shaded by the same functions as in
// phong.glsl (include/light_terms.glsl), shadows included, so C is what one pass of all
// the lights would give, up to the order of the float sum.

#if defined VERTEX_SHADER
#include "include/fullscreen_vs.glsl"

#elif defined FRAGMENT_SHADER
#include "include/lights_pars.glsl"
#include "include/shadows.glsl"
#include "include/light_terms.glsl"
uniform sampler2D u_base;      // B: radiance of every other light
uniform sampler2D u_gpos;      // xyz: P, w: occluder id + 2 (1: background)
uniform sampler2D u_gnormal;   // xyz: N, w: model face + 2
#if VERTEX_KD
#include "include/model_specular.glsl"
uniform sampler2D u_gkd;       // rgb: kd per pixel (the model's own colours)
uniform sampler2D u_gspec;     // the model's own ks and exponent per pixel (model_specular)
#endif
out vec4 f_color;
void main() {
    ivec2 px = ivec2(gl_FragCoord.xy);
    vec4 base = texelFetch(u_base, px, 0);
    vec4 gp = texelFetch(u_gpos, px, 0);
    if (gp.w < 1.5) {
        f_color = base;            // background
        return;
    }
    vec4 gn = texelFetch(u_gnormal, px, 0);
    vec3 P = gp.xyz;
    vec3 N = gn.xyz;
#if VERTEX_KD
    g_kd = texelFetch(u_gkd, px, 0).rgb;
    model_specular(texelFetch(u_gspec, px, 0));
#else
    g_kd = u_kd;
    g_ks = u_ks;
    g_shininess = u_shininess;
#endif
#if SHADOWS
    g_self = int(gp.w) - 2;
    g_face = int(gn.w) - 2;
#endif
    vec3 to_eye = u_eye - P;
    float dist = length(to_eye);
    vec3 V = dist > 0.0 ? to_eye / dist : N;
    vec3 c = vec3(0.0);
#if DIR_CAP > 0
    DirLight d = get_dir(0);
    c = shadowed(direct_light(d.color.rgb, d.L.xyz, N, V), d.L.w, d.color.w, P, d.L.xyz, 3.0e38);
#elif POINT_CAP > 0
    c = point_light(get_point(0), P, N, V);
#elif SPOT_CAP > 0
    c = spot_light(get_spot(0), P, N, V);
#elif AREA_CAP > 0
    c = area_lights(P, N, V);     // one light with a size (include/area.glsl)
#endif
    f_color = vec4(base.rgb + c, 1.0);
}
#endif
