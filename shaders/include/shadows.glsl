// Hard shadows, ray-traced against the scene's own geometry (lighteditor/scene/builtin.py):
// the floor square, the boxes and the spheres exactly (analytic), and the user's model
// through a bounding-volume hierarchy of its triangles (lighteditor/gpu/bvh.py). A light
// that casts shadows contributes nothing at P when the segment from P towards it (the
// ray against its direction for a directional light) meets geometry. Mirrored in
// lighteditor/reference/shadows.py under the same names.
//
// The drawn object itself is skipped (g_self): the floor, boxes and spheres are convex, so
// where N.L > 0 the segment leaves them and cannot meet them again; the model skips only
// the triangle being shaded (gl_PrimitiveID) and hits nearer than u_model_eps.
#if SHADOWS
#define MAX_BOXES 8
#define MAX_SPHERES 8
uniform int u_self;                    // occluder id of this draw (scenes.py)
int g_self;                            // the shaded surface: its occluder id (u_self, or the G-buffer's)
int g_face;                            // ... and its model face (gl_PrimitiveID), -1 elsewhere
#if SHADOW_BITS
uint g_vis_free;                       // bit k: the light with flag 1 + k is unblocked here (the vis pass)
#endif
uniform vec4 u_floor;                  // x: half size, y: height (origin-relative), z: id (-1: none)
uniform int u_num_boxes;
uniform vec4 u_box_lo[MAX_BOXES];      // xyz: corner, w: occluder id
uniform vec4 u_box_hi[MAX_BOXES];
uniform int u_num_spheres;
uniform vec4 u_spheres[MAX_SPHERES];   // xyz: centre, w: radius
uniform int u_sphere_base;             // occluder id of sphere 0
#if MODEL_BVH
// The hierarchy: 2 vec4 per node, (lo, first child or triangle), (hi, count); 3 per
// triangle, (v0, face id), (v1 - v0), (v2 - v0) (lighteditor/gpu/bvh.py). MODEL_BVH 2:
// shader storage buffers (GL 4.3; llvmpipe reads them about 1.5x faster than textures);
// MODEL_BVH 1: float textures, TEX_WIDTH texels a row (any GL 3.3).
#if MODEL_BVH == 2
layout(std430, binding = 3) readonly buffer BvhNodes { vec4 bvh_nodes[]; };
layout(std430, binding = 4) readonly buffer BvhTris { vec4 bvh_tris[]; };
#define BVH_NODE(i) bvh_nodes[i]
#define BVH_TRI(i) bvh_tris[i]
#else
uniform sampler2D u_bvh;
uniform sampler2D u_tris;
#define BVH_NODE(i) texelFetch(u_bvh, shadow_tex_coord(i), 0)
#define BVH_TRI(i) texelFetch(u_tris, shadow_tex_coord(i), 0)
#endif
uniform float u_model_eps;             // hits nearer than this along the segment are the surface itself
#endif

ivec2 shadow_tex_coord(int i) {
    return ivec2(i & 1023, i >> 10);
}

// 1 / D with zero components replaced by a tiny value of the same sign (no inf * 0 = NaN)
vec3 safe_inverse(vec3 D) {
    vec3 s = mix(vec3(-1.0), vec3(1.0), step(vec3(0.0), D));
    return 1.0 / mix(D, s * 1e-30, lessThan(abs(D), vec3(1e-30)));
}

// the segment P + t D, t in (0, tmax), meets the box [lo, hi]
bool box_blocks(vec3 lo, vec3 hi, vec3 P, vec3 invD, float tmax) {
    vec3 t0 = (lo - P) * invD;
    vec3 t1 = (hi - P) * invD;
    vec3 tn = min(t0, t1);
    vec3 tf = max(t0, t1);
    float enter = max(max(tn.x, tn.y), tn.z);
    float leave = min(min(tf.x, tf.y), tf.z);
    return enter <= leave && leave > 0.0 && enter < tmax;
}

bool sphere_blocks(vec4 s, vec3 P, vec3 D, float tmax) {
    vec3 h = s.xyz - P;
    float tca = dot(h, D);
    vec3 q = h - tca * D;              // the centre's offset from the ray (no cancellation)
    float d2 = dot(q, q);
    float r2 = s.w * s.w;
    if (d2 >= r2) {
        return false;
    }
    float thc = sqrt(r2 - d2);
    return tca + thc > 0.0 && tca - thc < tmax;
}

bool floor_blocks(vec3 P, vec3 D, float tmax) {
    if (D.y == 0.0) {
        return false;
    }
    float t = (u_floor.y - P.y) / D.y;
    if (!(t > 0.0 && t < tmax)) {
        return false;
    }
    vec2 xz = P.xz + t * D.xz;
    return abs(xz.x) <= u_floor.x && abs(xz.y) <= u_floor.x;
}

#if MODEL_BVH
#if ALPHA_MASK
// A masked model's faces for shadow rays (lighteditor/gpu/surfaces.py face_alpha): per face
// 3 texels, (uv0, uv1), (uv2, alpha0, alpha1), (alpha2, material row, 0, 0) of its corners'
// base colour coordinates and COLOR_0 alphas; a ray passes where the face is cut out.
#include "include/surface.glsl"
uniform sampler2D u_face_alpha;
bool face_cut_out(int f, float u, float v) {
    vec4 a = texelFetch(u_face_alpha, shadow_tex_coord(3 * f), 0);
    vec4 b = texelFetch(u_face_alpha, shadow_tex_coord(3 * f + 1), 0);
    vec4 c = texelFetch(u_face_alpha, shadow_tex_coord(3 * f + 2), 0);
    float w = 1.0 - u - v;
    return cut_out(int(c.y), w * a.xy + u * a.zw + v * b.xy, w * b.z + u * b.w + v * c.x);
}
#endif
// Where the segment P + t D, t in (0, tmax), enters the box [lo, hi]; BVH_MISS if it misses.
const float BVH_MISS = 3.4e38;
float box_entry(vec4 lo, vec4 hi, vec3 P, vec3 invD, float tmax) {
    vec3 t0 = (lo.xyz - P) * invD;
    vec3 t1 = (hi.xyz - P) * invD;
    vec3 tn = min(t0, t1);
    vec3 tf = max(t0, t1);
    float enter = max(max(tn.x, tn.y), tn.z);
    float leave = min(min(tf.x, tf.y), tf.z);
    return enter <= leave && leave > 0.0 && enter < tmax ? enter : BVH_MISS;
}

// Whether triangle k (stored order) meets the segment, the shaded face itself excepted.
bool triangle_blocks(int k, int self_face, vec3 P, vec3 D, float tmax) {
    vec4 v0 = BVH_TRI(3 * k);
    if (int(v0.w) == self_face) {
        return false;
    }
    vec3 e1 = BVH_TRI(3 * k + 1).xyz;
    vec3 e2 = BVH_TRI(3 * k + 2).xyz;
    // Moller-Trumbore
    vec3 pv = cross(D, e2);
    float det = dot(e1, pv);
    if (det == 0.0) {
        return false;
    }
    float inv = 1.0 / det;
    vec3 tv = P - v0.xyz;
    float u = dot(tv, pv) * inv;
    if (u < 0.0 || u > 1.0) {
        return false;
    }
    vec3 qv = cross(tv, e1);
    float v = dot(D, qv) * inv;
    if (v < 0.0 || u + v > 1.0) {
        return false;
    }
    float t = dot(e2, qv) * inv;
#if ALPHA_MASK
    return t > u_model_eps && t < tmax && !face_cut_out(int(v0.w), u, v);
#else
    return t > u_model_eps && t < tmax;
#endif
}

// Any hit: the first triangle found that meets the segment ends the walk. Both children's
// boxes are tested at their parent (the two are stored side by side), only those the
// segment meets are visited, the nearer first and the other kept on the stack.
bool model_blocks(vec3 P, vec3 D, vec3 invD, float tmax) {
    vec4 lo = BVH_NODE(0);
    vec4 hi = BVH_NODE(1);
    if (box_entry(lo, hi, P, invD, tmax) == BVH_MISS) {
        return false;
    }
    int stack[32];
    int sp = 0;
    int self_face = g_face;
    int first = int(lo.w);
    int count = int(hi.w);
    while (true) {
        if (count == 0) {
            vec4 lo_a = BVH_NODE(2 * first);
            vec4 hi_a = BVH_NODE(2 * first + 1);
            vec4 lo_b = BVH_NODE(2 * first + 2);
            vec4 hi_b = BVH_NODE(2 * first + 3);
            float ta = box_entry(lo_a, hi_a, P, invD, tmax);
            float tb = box_entry(lo_b, hi_b, P, invD, tmax);
            if (ta != BVH_MISS || tb != BVH_MISS) {
                bool a_first = ta <= tb;
                if (ta != BVH_MISS && tb != BVH_MISS && sp < 32) {
                    stack[sp++] = a_first ? first + 1 : first;
                }
                vec4 l = a_first ? lo_a : lo_b;
                vec4 h = a_first ? hi_a : hi_b;
                first = int(l.w);
                count = int(h.w);
                continue;
            }
        } else {
            for (int k = first; k < first + count; ++k) {
                if (triangle_blocks(k, self_face, P, D, tmax)) {
                    return true;
                }
            }
        }
        if (sp == 0) {
            break;
        }
        int node = stack[--sp];
        first = int(BVH_NODE(2 * node).w);
        count = int(BVH_NODE(2 * node + 1).w);
    }
    return false;
}
#endif

// 1 where the segment from P along unit L, of length dist, is free, else 0. ``mask``: the
// occluders that can block this light at all (lighteditor/gpu/shadows.py, occluder_masks):
// bit 0 the floor, 1 + k box k, 9 + k sphere k, 17 the model.
float visibility(vec3 P, vec3 L, float dist, int mask) {
    if ((mask & 1) != 0 && u_floor.z >= 0.0 && g_self != int(u_floor.z) && floor_blocks(P, L, dist)) {
        return 0.0;
    }
    vec3 invL = safe_inverse(L);
    for (int i = 0; i < u_num_boxes; ++i) {
        if (((mask >> (1 + i)) & 1) != 0 && int(u_box_lo[i].w) != g_self
                && box_blocks(u_box_lo[i].xyz, u_box_hi[i].xyz, P, invL, dist)) {
            return 0.0;
        }
    }
    for (int i = 0; i < u_num_spheres; ++i) {
        if (((mask >> (9 + i)) & 1) != 0 && u_sphere_base + i != g_self
                && sphere_blocks(u_spheres[i], P, L, dist)) {
            return 0.0;
        }
    }
#if MODEL_BVH
    if (((mask >> 17) & 1) != 0 && model_blocks(P, L, invL, dist)) {
        return 0.0;
    }
#endif
    return 1.0;
}
#endif
