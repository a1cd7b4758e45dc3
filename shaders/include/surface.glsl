// A model's surface beyond its base colour (lighteditor/io/surface_table.py): per material row
// five texture slots (normal, metallic-roughness, occlusion, emissive, the base colour for its
// alpha: first texel, width, height (0: none), sampler) and three factor texels ((emissive rgb,
// normal scale), (occlusion strength, metallic, roughness, 1 where metallic-roughness is per
// texel), (base alpha, alpha cutoff, alpha mode: 0 opaque, 1 mask, 2 blend, 0)). NORMAL_MAP
// compiles the normal map in, SURFACE_TEX the colour maps (with VERTEX_KD only), ALPHA_MASK
// the cut-outs (in every pass and in shadow rays). Mirrored function by function in
// lighteditor/reference/surface.py.
#ifndef SURFACE_GLSL
#define SURFACE_GLSL

#include "include/texels.glsl"

uniform isampler2D u_mat_slots;
uniform sampler2D u_mat_factors;

ivec4 mat_slot(int m, int k) {
    return texelFetch(u_mat_slots, ivec2((m & 1023) * 5 + k, m >> 10), 0);
}

vec4 mat_factor(int m, int k) {
    return texelFetch(u_mat_factors, ivec2((m & 1023) * 3 + k, m >> 10), 0);
}

// The surface's alpha: the base colour factor's alpha x COLOR_0's x the base colour texture's.
float surface_alpha(int m, vec2 uv, float vertex_alpha) {
    ivec4 s = mat_slot(m, 4);
    float a = mat_factor(m, 2).x * vertex_alpha;
    return s.y > 0 ? a * sample_texture(s, s.w, uv, true).a : a;
}

// Whether material m cuts this point out (alphaMode MASK, alpha below the cutoff).
bool cut_out(int m, vec2 uv, float vertex_alpha) {
    vec4 f = mat_factor(m, 2);
    return f.z == 1.0 && surface_alpha(m, uv, vertex_alpha) < f.y;
}

#if NORMAL_MAP
// The unit normal n turned by the normal map of material m at uv: the tangent made orthogonal
// to n, the bitangent cross(n, t) times the handedness, the texel (2 c - 1) with x and y
// times the scale, renormalised. n itself where the material has no map (or no tangent).
vec3 normal_mapped(vec3 n, vec4 tangent, vec2 uv, int m) {
    ivec4 slot = mat_slot(m, 0);
    if (slot.y == 0) {
        return n;
    }
    vec3 t = tangent.xyz - n * dot(n, tangent.xyz);
    float tl = length(t);
    if (!(tl > 0.0)) {
        return n;
    }
    t /= tl;
    vec3 b = cross(n, t) * (tangent.w < 0.0 ? -1.0 : 1.0);
    vec3 c = sample_texture(slot, slot.w, uv, false).rgb * 2.0 - 1.0;
    float scale = mat_factor(m, 0).w;
    vec3 p = t * (c.x * scale) + b * (c.y * scale) + n * c.z;
    float pl = length(p);
    return pl > 0.0 ? p / pl : n;
}
#endif

#if SURFACE_TEX
vec3 g_emission;

// Phong's exponent of glTF roughness (lighteditor/io/gltf_mesh.py phong_from_pbr).
float pbr_exponent(float roughness) {
    float alpha = max(roughness * roughness, 1e-4);
    return clamp((2.0 / (alpha * alpha) - 2.0) / 4.0, 1.0, 10000.0);
}

// After model_kd and model_specular: metallic-roughness per texel (g_kd is then the base
// colour: kd = base (1 - metallic), ks = mix(0.04, base, metallic)), occlusion (it scales the
// ambient term only) and emission.
void surface_colours(int m, vec2 uv_mr, vec2 uv_occ, vec2 uv_em) {
    vec4 f0 = mat_factor(m, 0);
    vec4 f1 = mat_factor(m, 1);
    if (f1.w > 0.5) {
        ivec4 mr = mat_slot(m, 1);
        vec4 t = sample_texture(mr, mr.w, uv_mr, false);
        float metal = f1.y * t.b;
        vec3 base = g_kd;
        g_kd = base * (1.0 - metal);
        g_ks = mix(vec3(0.04), base, metal);
        g_shininess = pbr_exponent(f1.z * t.g);
    }
    ivec4 occ = mat_slot(m, 2);
    g_occlusion = occ.y > 0 ? 1.0 + f1.x * (sample_texture(occ, occ.w, uv_occ, false).r - 1.0) : 1.0;
    ivec4 em = mat_slot(m, 3);
    g_emission = em.y > 0 ? f0.rgb * sample_texture(em, em.w, uv_em, true).rgb : f0.rgb;
}
#endif
#endif
