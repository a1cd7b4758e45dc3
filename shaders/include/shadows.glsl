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
uniform vec4 u_floor;                  // x: half size, y: height (origin-relative), z: id (-1: none)
uniform int u_num_boxes;
uniform vec4 u_box_lo[MAX_BOXES];      // xyz: corner, w: occluder id
uniform vec4 u_box_hi[MAX_BOXES];
uniform int u_num_spheres;
uniform vec4 u_spheres[MAX_SPHERES];   // xyz: centre, w: radius
uniform int u_sphere_base;             // occluder id of sphere 0
#if MODEL_BVH
uniform sampler2D u_bvh;               // 2 texels per node: (lo, first child or triangle), (hi, count)
uniform sampler2D u_tris;              // 3 texels per triangle: (v0, face id), (v1 - v0), (v2 - v0)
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
bool model_blocks(vec3 P, vec3 D, vec3 invD, float tmax) {
    int stack[32];
    int sp = 0;
    int node = 0;
    int self_face = g_face;
    while (true) {
        vec4 a = texelFetch(u_bvh, shadow_tex_coord(2 * node), 0);
        vec4 b = texelFetch(u_bvh, shadow_tex_coord(2 * node + 1), 0);
        if (box_blocks(a.xyz, b.xyz, P, invD, tmax)) {
            int count = int(b.w);
            int first = int(a.w);
            if (count == 0) {
                if (sp < 32) {
                    stack[sp++] = first + 1;
                }
                node = first;
                continue;
            }
            for (int k = first; k < first + count; ++k) {
                vec4 v0 = texelFetch(u_tris, shadow_tex_coord(3 * k), 0);
                if (int(v0.w) == self_face) {
                    continue;
                }
                vec3 e1 = texelFetch(u_tris, shadow_tex_coord(3 * k + 1), 0).xyz;
                vec3 e2 = texelFetch(u_tris, shadow_tex_coord(3 * k + 2), 0).xyz;
                // Moller-Trumbore
                vec3 pv = cross(D, e2);
                float det = dot(e1, pv);
                if (det == 0.0) {
                    continue;
                }
                float inv = 1.0 / det;
                vec3 tv = P - v0.xyz;
                float u = dot(tv, pv) * inv;
                if (u < 0.0 || u > 1.0) {
                    continue;
                }
                vec3 qv = cross(tv, e1);
                float v = dot(D, qv) * inv;
                if (v < 0.0 || u + v > 1.0) {
                    continue;
                }
                float t = dot(e2, qv) * inv;
                if (t > u_model_eps && t < tmax) {
                    return true;
                }
            }
        }
        if (sp == 0) {
            break;
        }
        node = stack[--sp];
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
