#version 330 core
// Forward Phong: one pass, all lights, output linear radiance (unclamped) to a
// float target. Positions are relative to the shading origin (lighteditor/scene/camera.py).
// With IMPOSTOR the draw is a sphere's bounding box (back faces), and each fragment
// ray-casts the exact sphere: its point, normal and depth (lighteditor/scene/builtin.py).
// A model's shadows in three passes (lighteditor/gpu/shadow_cache.py): ID_PASS writes which
// fragment shows at each pixel, VIS_PASS traces the shadow rays of that fragment only,
// SHADOW_BITS shades it reading their answers (no ray code in the shading program).

#if defined VERTEX_SHADER
in vec3 in_position;
in vec3 in_normal;
uniform mat4 u_model_rel;   // model, then translation by -origin
uniform mat4 u_view_proj;   // origin-relative world to clip
uniform mat3 u_normal_matrix;
uniform vec2 u_jitter;      // sub-pixel offset of this sample, in clip units (anti-aliasing)
out vec3 v_pos;
out vec3 v_normal;
invariant gl_Position;      // the three passes of a model's shadows compare depths: equal
#if VERTEX_KD
in vec3 in_kd;              // the mesh's base colour factor (linear)
in vec2 in_uv;
in ivec4 in_tex;            // first texel, width, height (0: no texture), 1: own colour
in vec4 in_spec;            // the mesh's own ks (rgb) and exponent (w); -1: the preset's
out vec3 v_kd;
out vec2 v_uv;
flat out ivec4 v_tex;
flat out vec4 v_spec;
#endif
#if NORMAL_MAP || SURFACE_TEX || ALPHA_MASK || ALPHA_BLEND
in int in_mat;              // the material row (include/surface.glsl)
in vec4 in_uv_a;            // the normal and metallic-roughness textures' coordinates
in vec4 in_uv_b;            // the occlusion and emissive textures' coordinates
in vec4 in_uv_c;            // the base colour texture's (for its alpha), COLOR_0's alpha
flat out int v_mat;
out vec4 v_uv_a;
out vec4 v_uv_b;
out vec4 v_uv_c;
#endif
#if NORMAL_MAP
in vec4 in_tangent;         // world xyz, handedness w
out vec4 v_tangent;
#endif
void main() {
#if VERTEX_KD
    v_kd = in_kd;
    v_uv = in_uv;
    v_tex = in_tex;
    v_spec = in_spec;
#endif
#if NORMAL_MAP || SURFACE_TEX || ALPHA_MASK || ALPHA_BLEND
    v_mat = in_mat;
    v_uv_a = in_uv_a;
    v_uv_b = in_uv_b;
    v_uv_c = in_uv_c;
#endif
#if NORMAL_MAP
    v_tangent = vec4(mat3(u_model_rel) * in_tangent.xyz, in_tangent.w);
#endif
    vec4 p = u_model_rel * vec4(in_position, 1.0);
    v_pos = p.xyz;
    v_normal = u_normal_matrix * in_normal;
    vec4 clip = u_view_proj * p;
    gl_Position = vec4(clip.xy + u_jitter * clip.w, clip.zw);
}

#elif defined FRAGMENT_SHADER
#include "include/lights_pars.glsl"
#include "include/culling_pars.glsl"
#include "include/shadows.glsl"
#include "include/light_terms.glsl"
in vec3 v_pos;
in vec3 v_normal;
#if VERTEX_KD
#include "include/model_kd.glsl"
in vec3 v_kd;
in vec2 v_uv;
flat in ivec4 v_tex;
flat in vec4 v_spec;
#endif
#if NORMAL_MAP || SURFACE_TEX || ALPHA_MASK || ALPHA_BLEND
#include "include/surface.glsl"
flat in int v_mat;
in vec4 v_uv_a;
in vec4 v_uv_b;
in vec4 v_uv_c;
#endif
#if NORMAL_MAP
in vec4 v_tangent;
#endif
uniform int u_face_base;    // the model's faces before this draw (its double-sided faces are a second draw)
uniform int u_two_sided;    // 1: a face seen from behind is shaded with its normal reversed (a model's)
#if SURFACE_TEX
uniform float u_emission;   // 1: the model's emission is added (0 in the light groups' passes)
#endif

// This fragment's face of the model (gl_PrimitiveID counts from each draw's first).
int face_id() {
    return gl_PrimitiveID + u_face_base;
}

// The unit shading normal: interpolated, turned by the normal map, reversed behind.
vec3 shading_normal() {
    float n = length(v_normal);
    vec3 N = n > 0.0 ? v_normal / n : vec3(0.0, 1.0, 0.0);
#if NORMAL_MAP
    N = normal_mapped(N, v_tangent, v_uv_a.xy, v_mat);
#endif
    return (u_two_sided != 0 && !gl_FrontFacing) ? -N : N;
}
#if ALPHA_MASK
#define ALPHA_TEST() if (cut_out(v_mat, v_uv_c.xy, v_uv_c.z)) { discard; }
#else
#define ALPHA_TEST()
#endif
#if ID_PASS
uniform uint u_item;        // this draw: its item + 1
layout(location = 0) out uvec2 f_id;
void main() {
    ALPHA_TEST()
    f_id = uvec2(u_item, uint(face_id()));
}
#else
#if SHADOW_BITS || VIS_PASS
uniform usampler2D u_ids;   // the id pass: (item + 1, primitive) of the fragment that shows
uniform uint u_item;
uniform usampler2D u_vis;   // per pixel: bits of the casting lights traced there, and those unblocked
// Whether this fragment is the one the id pass kept (the first drawn of the nearest: as a
// plain depth test keeps); the depth test (equal) has already dropped the farther ones.
bool shown() {
    uvec2 id = texelFetch(u_ids, ivec2(gl_FragCoord.xy), 0).xy;
    return id.x == u_item && id.y == uint(face_id());
}
#endif
#if VIS_PASS
uniform uint u_vis_valid;   // bits of the lights whose rays are unchanged since u_vis was written
layout(location = 0) out uvec2 f_vis;
#else
layout(location = 0) out vec4 f_color;
#endif
#if ENCODE_OUT
// the 8-bit image straight from this pass (gpu/direct.py): encode.glsl's arithmetic on
// f_color, where nothing reads the radiance before the frame is shown
#include "include/encode_srgb.glsl"
uniform float u_out_scale;    // 2^exposure_ev
layout(location = 1) out vec4 f_encoded;
#endif
#if GBUFFER
// the deep framebuffer of incremental relighting (lighteditor/gpu/relight.py): what the
// shading of one more light needs per pixel, exactly as this pass had it
layout(location = 1) out vec4 f_pos;      // xyz: P (origin-relative), w: occluder id + 2 (1: background)
layout(location = 2) out vec4 f_normal;   // xyz: unit N, w: model face + 2 (1: none)
#if VERTEX_KD
layout(location = 3) out vec4 f_kd;       // rgb: this fragment's kd (the model's own colours only)
layout(location = 4) out vec4 f_spec;     // the mesh's own ks and exponent, as model_specular reads them
#endif
#if !SHADOWS
uniform int u_self;
#endif
#endif
#if IMPOSTOR
uniform vec4 u_sphere;      // origin-relative centre, radius
uniform mat4 u_view_proj;
uniform vec3 u_forward;     // unit view direction
uniform float u_near;

// The exact sphere along the ray from the eye through v_pos (a point of the proxy box):
// the nearer hit in front of the near plane, else the farther one (the camera is inside).
bool sphere_hit(out vec3 P, out vec3 N) {
    vec3 D = normalize(v_pos - u_eye);
    vec3 h = u_sphere.xyz - v_pos;
    float tca = dot(h, D);
    vec3 q = h - tca * D;
    float d2 = dot(q, q);
    float r2 = u_sphere.w * u_sphere.w;
    if (d2 >= r2) {
        return false;
    }
    float thc = sqrt(r2 - d2);
    P = v_pos + (tca - thc) * D;
    if (dot(P - u_eye, u_forward) < u_near) {
        P = v_pos + (tca + thc) * D;
        if (dot(P - u_eye, u_forward) < u_near) {
            return false;
        }
    }
    N = (P - u_sphere.xyz) / u_sphere.w;
    return true;
}
#endif

#if VIS_PASS
// The shadow rays of the fragment that shows, for the casting lights with a bit (flag 1 + k)
// among those this pixel evaluates, where the shading will ask (N.L > 0, inside the cone);
// bits traced before for an unchanged light are kept.
void main() {
    if (!shown()) {
        discard;
    }
    ALPHA_TEST()
    vec3 P = v_pos;
    vec3 N = shading_normal();
    g_self = u_self;
    g_face = u_self == MODEL_ID ? face_id() : -1;
    uvec2 vis = texelFetch(u_vis, ivec2(gl_FragCoord.xy), 0).xy & uvec2(u_vis_valid);
    vis_trace_all(P, N, vis);
    f_vis = vis;
}
#else
void main() {
    ALPHA_TEST()
#if SHADOW_BITS
    if (!shown()) {
        discard;
    }
    g_vis_free = texelFetch(u_vis, ivec2(gl_FragCoord.xy), 0).y;
#endif
    vec3 P = v_pos;
    vec3 N;
#if VERTEX_KD
    g_kd = model_kd(v_kd, v_uv, v_tex);
    model_specular(v_spec);
#if SURFACE_TEX
    surface_colours(v_mat, v_uv_a.zw, v_uv_b.xy, v_uv_b.zw);
#endif
#else
    g_kd = u_kd;
    g_ks = u_ks;
    g_shininess = u_shininess;
#endif
#if (SHADOWS && !SHADOW_BITS) || GBUFFER
    int face = u_self == MODEL_ID ? face_id() : -1;
#endif
#if SHADOWS && !SHADOW_BITS
    g_self = u_self;
    g_face = face;
#endif
#if IMPOSTOR
    if (!sphere_hit(P, N)) {
        discard;
    }
    vec4 clip = u_view_proj * vec4(P, 1.0);
    gl_FragDepth = 0.5 * (clip.z / clip.w) + 0.5;
#else
    N = shading_normal();
#endif
#if HEATMAP
    f_color = vec4(vec3(lights_shaded(P)), 1.0);     // a count, not light
#elif SURFACE_TEX
    f_color = vec4(shade(P, N) + u_emission * g_emission, 1.0);
#else
    f_color = vec4(shade(P, N), 1.0);
#endif
#if ALPHA_BLEND
    f_color.a = surface_alpha(v_mat, v_uv_c.xy, v_uv_c.z);   // blended over (gpu/surfaces.py draw_blended)
#endif
#if ENCODE_OUT
    vec3 c_out = clamp(f_color.rgb * u_out_scale, 0.0, 1.0);
#if ENCODE_OUT == 2
    c_out = encode_srgb(c_out);
#endif
    f_encoded = vec4(c_out, 1.0);
#endif
#if GBUFFER
    f_pos = vec4(P, float(u_self) + 2.0);
    f_normal = vec4(N, float(face) + 2.0);
#if VERTEX_KD
    f_kd = vec4(g_kd, 1.0);
#if SURFACE_TEX
    f_spec = vec4(g_ks, g_shininess);     // per texel: as resolved here (model_specular reads it back)
#else
    f_spec = v_spec;
#endif
#endif
#endif
}
#endif
#endif
#endif
