// IES profiles (lighteditor/gpu/profiles.py, profile_run), compiled in where a light has one
// (IES: 1 every table evenly spaced, 2 some searched): each profile a run of RGBA32F texels in
// u_ies (TEX_WIDTH a row): (nv, nh, first, last vertical angle), nv or nh negative where those
// angles are unevenly spaced; nv vertical then nh horizontal angles over 0-360 (its symmetry
// unfolded) in x; then per cell of the table its four corners. A light's direction.w is its
// own texel's index + 1 (0: none): its horizontal angle 0 (xyz) and its profile's run (w).
// Mirrored by lighteditor/reference/light_terms.py's ies_factor, which reads the table as
// written (its own folding) through lighteditor/io/ies.py.
#if IES

uniform sampler2D u_ies;

vec4 ies_at(int i) {
    return texelFetch(u_ies, ivec2(i & (TEX_WIDTH - 1), i >> TEX_SHIFT), 0);
}

// Where x lies among n increasing angles from x0 to x1 at ``at``: the cell's index
// (0..n-2; 0 for one angle) and x's place in it (0..1). Evenly spaced angles are indexed directly; with IES 2,
// uneven ones (``even`` false) are found by bisection.
int ies_find(int at, int n, bool even, float x, float x0, float x1, out float w) {
#if IES == 2
    if (!even) {
        int lo = 0;
        int hi = n - 1;
        while (hi - lo > 1) {
            int mid = (lo + hi) >> 1;
            if (ies_at(at + mid).x <= x) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        float a0 = ies_at(at + lo).x;
        w = clamp((x - a0) / (ies_at(at + lo + 1).x - a0), 0.0, 1.0);
        return lo;
    }
#endif
    float t = n > 1 ? (x - x0) * (float(n - 1) / (x1 - x0)) : 0.0;
    int i = clamp(int(t), 0, max(n - 2, 0));
    w = clamp(t - float(i), 0.0, 1.0);
    return i;
}

// atan(y, x) in degrees for y >= 0 (0..180): a minimax polynomial on [0, 1] (error under
// 2e-5 degrees) after the usual reductions; cheaper than atan() on a CPU rasteriser.
float ies_atan_deg(float y, float x) {
    float ax = abs(x);
    float m = max(ax, y);
    float t = m > 0.0 ? min(ax, y) / m : 0.0;
    float s = t * t;
    float r = t * (0.99997726 + s * (-0.33262347 + s * (0.19354346 + s * (-0.11643287 + s * (0.05265332
                   + s * -0.01172120)))));
    r = y > ax ? 1.57079633 - r : r;
    r = x < 0.0 ? 3.14159265 - r : r;
    return degrees(r);
}

// The profile (over its peak) of a light with direction D and texel ``slot`` toward
// unit ``out_dir`` (from the light to the point): bilinear in vertical and horizontal angle,
// 0 outside the vertical range.
float ies_factor(float slot, vec3 D, vec3 out_dir) {
    vec4 own = ies_at(max(int(slot) - 1, 0));       // the light's horizontal angle 0, its profile's run
    int base = int(own.w);
    vec4 head = ies_at(base);                       // nv, nh (negative: uneven), vertical range
    vec3 X = own.xyz;
    vec3 Z = cross(X, D);
    float x = dot(out_dir, X);
    float z = dot(out_dir, Z);
    float theta = ies_atan_deg(sqrt(x * x + z * z), dot(out_dir, D));   // exact near the axis, unlike acos
    int nv = int(abs(head.x));
    int nh = int(abs(head.y));
    float a = 0.0;
    int i = nv > 1 ? ies_find(base + 1, nv, head.x > 0.0, theta, head.z, head.w, a) : 0;
    // (no branches or early returns: a CPU rasteriser runs both sides of one anyway)
    float b = 0.0;
    int j = 0;
    if (nh > 1) {                   // (the same for every pixel of a light: a round profile skips it)
        float phi = ies_atan_deg(abs(z), x);
        phi = z < 0.0 ? 360.0 - phi : phi;
        j = ies_find(base + 1 + nv, nh, head.y > 0.0, phi, 0.0, 360.0, b);
    }
    vec4 c = ies_at(base + 1 + nv + nh + j * max(nv - 1, 1) + i);     // the cell's four corners
    float f = mix(mix(c.x, c.y, a), mix(c.z, c.w, a), b);
    return theta < head.z || theta > head.w ? 0.0 : f;                // 0 outside the vertical range
}
#endif
