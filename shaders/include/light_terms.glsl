// Attenuation, the spot cone and the Phong terms. Mirrored function by function,
// with the same names, in lighteditor/reference/light_terms.py.

const float NEAR_LIGHT_EPS = 1e-5;

#include "include/ies.glsl"

float attenuation(vec4 att, float d) {
    float a = 1.0 / (att.x + att.y * d + att.z * d * d);
    // glTF's window, 0 from the range att.w on: the light's own range (1e30, none: the window
    // is exactly 1), or with WINDOWED (the inexact fast end) the smaller of it and the strategy's
    float x = d / att.w;
    float w = clamp(1.0 - x * x * x * x, 0.0, 1.0);
    return a * (w * w);
}

float spot_factor(float cos_theta, vec4 cone) {
    if (cone.z == 0.0) {                     // a hard edge
        return cos_theta >= cone.x ? 1.0 : 0.0;
    }
    float t = clamp((cos_theta - cone.x) * cone.z, 0.0, 1.0);
    return cone.w > 0.5 ? t * t * (3.0 - 2.0 * t) : t;   // smooth: Blender's blend (Cycles' smoothstep)
}

// Diffuse + specular of one light of radiance `radiance` arriving along unit L.
vec3 direct_light(vec3 radiance, vec3 L, vec3 N, vec3 V) {
    float n_dot_l = dot(N, L);
    if (n_dot_l <= 0.0) {
        return vec3(0.0);
    }
    vec3 R = reflect(-L, N);
    float r_dot_v = max(dot(R, V), 0.0);
    float spec = r_dot_v > 0.0 ? pow(r_dot_v, g_shininess) : 0.0;
    return radiance * (g_kd * n_dot_l + g_ks * spec);
}

// Unit vector to a positional light and its distance; L = N when the light is
// within NEAR_LIGHT_EPS of the surface point.
vec3 light_vector(vec3 light_pos, vec3 P, vec3 N, out float d) {
    vec3 Lv = light_pos - P;
    d = length(Lv);
    return d < NEAR_LIGHT_EPS ? N : Lv / d;
}

// A light's contribution c at P, times its visibility where it casts shadows (flag > 0.5);
// the segment is traced only where c is not already 0, against the occluders in ``mask``.
vec3 shadowed(vec3 c, float flag, float mask, vec3 P, vec3 L, float dist) {
#if SHADOWS
    if (flag > 0.5 && max(max(c.r, c.g), c.b) > 0.0) {
#if SHADOW_BITS
        // the vis pass's answer (phong.glsl): flag = 1 + the light's bit
        return ((g_vis_free >> uint(int(flag) - 1)) & 1u) != 0u ? c : vec3(0.0);
#else
        return c * visibility(P, L, dist, int(mask));
#endif
    }
#endif
    return c;
}

// A point or spot light's unshadowed term at P, and its unit vector and distance.
vec3 point_term(PointLight light, vec3 P, vec3 N, vec3 V, out vec3 L, out float d) {
    L = light_vector(light.position.xyz, P, N, d);
    float att = d < NEAR_LIGHT_EPS ? 1.0 / light.att.x : attenuation(light.att, d);
    return direct_light(light.color.rgb * att, L, N, V);
}

vec3 spot_term(SpotLight light, vec3 P, vec3 N, vec3 V, out vec3 L, out float d) {
    L = light_vector(light.position.xyz, P, N, d);
    float att = d < NEAR_LIGHT_EPS ? 1.0 / light.att.x : attenuation(light.att, d);
    float spot = spot_factor(dot(-L, light.direction.xyz), light.cone);
#if IES
    if (light.direction.w > 0.5 && spot > 0.0) {      // an IES profile (include/ies.glsl)
        spot *= ies_factor(light.direction.w, light.direction.xyz, -L);
    }
#endif
    return direct_light(light.color.rgb * (att * spot), L, N, V);
}

vec3 point_light(PointLight light, vec3 P, vec3 N, vec3 V) {
    vec3 L;
    float d;
    vec3 c = point_term(light, P, N, V, L, d);
    return shadowed(c, light.position.w, light.color.w, P, L, d);
}

vec3 spot_light(SpotLight light, vec3 P, vec3 N, vec3 V) {
    vec3 L;
    float d;
    vec3 c = spot_term(light, P, N, V, L, d);
    return shadowed(c, light.position.w, light.color.w, P, L, d);
}

#if DIR_CAP > 0
#define N_DIR u_num_dir
#else
#define N_DIR 0
#endif

// What one loop over every light that shade() evaluates at P runs through: (directional,
// point, spot) counts, and with CULLED the piece's lists (offsets and counts); the k-th point
// or spot light of that loop.
ivec3 loop_counts(vec3 P, out ivec4 lists) {
    lists = ivec4(0);
    int np = 0;
    int ns = 0;
#if CULLED
    lists = piece_lists(P);
    np = POINT_CAP > 0 ? lists.y : 0;
    ns = SPOT_CAP > 0 ? lists.w : 0;
#else
#if POINT_CAP > 0
    np = u_num_point;
#endif
#if SPOT_CAP > 0
    ns = u_num_spot;
#endif
#endif
    return ivec3(N_DIR, np, ns);
}

#if POINT_CAP > 0
PointLight loop_point(ivec4 lists, int k) {
#if CULLED
    return get_point(light_index(lists.x + k));
#else
    return get_point(k);
#endif
}
#endif

#if SPOT_CAP > 0
SpotLight loop_spot(ivec4 lists, int k) {
#if CULLED
    return get_spot(light_index(lists.z + k));
#else
    return get_spot(k);
#endif
}
#endif

#if VIS_PASS
// phong.glsl's VIS_PASS: the shadow rays of every casting light with a bit (flag 1 + k, k < 32)
// among the lights shade() evaluates here, not traced yet (vis.x); vis.y gets the unblocked.
// Traced only where shade() asks (N.L > 0, inside a spot's cone: elsewhere its term is 0, so
// the bit is never read); L and the distance exactly as shade() has them. One loop, so the
// hierarchy's walk is inlined once.
void vis_trace_all(vec3 P, vec3 N, inout uvec2 vis) {
    ivec4 lists;
    ivec3 n = loop_counts(P, lists);
    int nd = n.x;
    int np = n.y;
    int ns = n.z;
    for (int j = 0; j < nd + np + ns; ++j) {
        vec3 L = N;
        float d = 3.0e38;
        float flag = 0.0;
        float mask = 0.0;
        bool lit = true;                         // false: outside a spot's cone
#if DIR_CAP > 0
        if (j < nd) {
            DirLight dl = get_dir(j);
            L = dl.L.xyz;
            flag = dl.L.w;
            mask = dl.color.w;
        }
#endif
#if POINT_CAP > 0
        if (j >= nd && j < nd + np) {
            PointLight pl = loop_point(lists, j - nd);
            flag = pl.position.w;
            mask = pl.color.w;
            if (flag > 0.5) {
                L = light_vector(pl.position.xyz, P, N, d);
            }
        }
#endif
#if SPOT_CAP > 0
        if (j >= nd + np) {
            SpotLight sl = loop_spot(lists, j - nd - np);
            flag = sl.position.w;
            mask = sl.color.w;
            if (flag > 0.5) {
                L = light_vector(sl.position.xyz, P, N, d);
                lit = spot_factor(dot(-L, sl.direction.xyz), sl.cone) > 0.0;
            }
        }
#endif
        if (flag < 0.5 || flag > 32.5) {
            continue;
        }
        uint bit = 1u << uint(int(flag) - 1);
        if ((vis.x & bit) != 0u) {
            continue;
        }
        vis.x |= bit;
        if (!(lit && dot(N, L) > 0.0) || visibility(P, L, d, int(mask)) > 0.5) {
            vis.y |= bit;
        }
    }
}
#endif


#if AREA_CAP > 0
#include "include/area.glsl"
#endif

// Every light with a size at P (include/area.glsl): with CULLED those on the piece's list; no shadows yet.
vec3 area_lights(vec3 P, vec3 N, vec3 V) {
    vec3 c = vec3(0.0);
#if AREA_CAP > 0
    c = area_sum(P, N, V);
#endif
    return c;
}

// Sum of every light at origin-relative position P with unit normal N. With CULLED,
// only the point and spot lights on this piece's lists (those that can matter here).
#if !(SHADOWS && MODEL_BVH)
vec3 shade(vec3 P, vec3 N) {
    vec3 to_eye = u_eye - P;
    float dist = length(to_eye);
    vec3 V = dist > 0.0 ? to_eye / dist : N;
    vec3 c = u_ambient * AMBIENT_KD;
#if DIR_CAP > 0
    for (int i = 0; i < u_num_dir; ++i) {
        DirLight d = get_dir(i);
        c += shadowed(direct_light(d.color.rgb, d.L.xyz, N, V), d.L.w, d.color.w, P, d.L.xyz, 3.0e38);
    }
#endif
#if CULLED
    ivec4 lists = piece_lists(P);
#endif
#if POINT_CAP > 0
#if CULLED
    for (int k = 0; k < lists.y; ++k) {
        c += point_light(get_point(light_index(lists.x + k)), P, N, V);
    }
#else
    for (int i = 0; i < u_num_point; ++i) {
        c += point_light(get_point(i), P, N, V);
    }
#endif
#endif
#if SPOT_CAP > 0
#if CULLED
    for (int k = 0; k < lists.w; ++k) {
        c += spot_light(get_spot(light_index(lists.z + k)), P, N, V);
    }
#else
    for (int i = 0; i < u_num_spot; ++i) {
        c += spot_light(get_spot(i), P, N, V);
    }
#endif
#endif
    c += area_lights(P, N, V);
    return c;
}
#else
// With shadows through a model's hierarchy: one loop over the directional, then point, then spot lights (the order of the sum as
// three loops above would have it), so that the shadow test, a large function, is inlined
// once (a fifth less time on llvmpipe; without it, or with the built-in scenes' small
// analytic tests, the three loops are faster).
vec3 shade(vec3 P, vec3 N) {
    vec3 to_eye = u_eye - P;
    float dist = length(to_eye);
    vec3 V = dist > 0.0 ? to_eye / dist : N;
    vec3 c = u_ambient * AMBIENT_KD;
    ivec4 lists;
    ivec3 n = loop_counts(P, lists);
    int nd = n.x;
    int np = n.y;
    int ns = n.z;
    for (int j = 0; j < nd + np + ns; ++j) {
        vec3 term = vec3(0.0);
        vec3 L = N;
        float d = 3.0e38;
        vec4 flags = vec4(0.0);                  // x: the shadow flag, y: the occluder mask
#if DIR_CAP > 0
        if (j < nd) {
            DirLight dl = get_dir(j);
            L = dl.L.xyz;
            term = direct_light(dl.color.rgb, L, N, V);
            flags = vec4(dl.L.w, dl.color.w, 0.0, 0.0);
        }
#endif
#if POINT_CAP > 0
        if (j >= nd && j < nd + np) {
            PointLight pl = loop_point(lists, j - nd);
            term = point_term(pl, P, N, V, L, d);
            flags = vec4(pl.position.w, pl.color.w, 0.0, 0.0);
        }
#endif
#if SPOT_CAP > 0
        if (j >= nd + np) {
            SpotLight sl = loop_spot(lists, j - nd - np);
            term = spot_term(sl, P, N, V, L, d);
            flags = vec4(sl.position.w, sl.color.w, 0.0, 0.0);
        }
#endif
        c += shadowed(term, flags.x, flags.y, P, L, d);
    }
    c += area_lights(P, N, V);
    return c;
}
#endif

#if HEATMAP
// Light complexity (lighteditor/gpu/complexity.py): how many lights shade() evaluates at P
// (directional, and the point and spot lights of the piece's lists when CULLED, else all of
// them), and the ambient lights (summed into one term: counted, as the audit counts them, at
// no cost of their own): what this pixel pays.
uniform float u_heat_ambient;    // the ambient lights that contribute
float lights_shaded(vec3 P) {
    ivec4 lists;
    ivec3 n = loop_counts(P, lists);
#if AREA_CAP > 0 && CULLED
    return float(n.x + n.y + n.z + piece_area_lists(P).w) + u_heat_ambient;
#elif AREA_CAP > 0
    return float(n.x + n.y + n.z + u_num_area) + u_heat_ambient;
#else
    return float(n.x + n.y + n.z) + u_heat_ambient;
#endif
}
#endif
