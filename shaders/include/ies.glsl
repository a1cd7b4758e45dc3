// IES profiles (lighteditor/gpu/profiles.py): each profile a run in u_ies (one float a
// texel, TEX_WIDTH a row): nv, nh, nv vertical angles, nh horizontal angles over 0-360
// (its symmetry unfolded), nh rows of nv values over the peak. A light's direction.w is its
// run's offset + 1 (0: none), cone.w the angle of its horizontal angle 0 in ies_basis(D).
// Mirrored by lighteditor/reference/light_terms.py's ies_factor, which reads the table as
// written (its own folding) through lighteditor/io/ies.py.

uniform sampler2D u_ies;

float ies_at(int i) {
    return texelFetch(u_ies, ivec2(i & (TEX_WIDTH - 1), i >> TEX_SHIFT), 0).r;
}

// The last of n increasing angles at ``at`` that is <= x (x within them), as 0..n-2.
int ies_find(int at, int n, float x) {
    int lo = 0;
    int hi = n - 1;
    while (hi - lo > 1) {
        int mid = (lo + hi) >> 1;
        if (ies_at(at + mid) <= x) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    return lo;
}

// Duff et al. 2017's orthonormal basis around unit d (gpu/profiles.py's onb).
void ies_basis(vec3 d, out vec3 b1, out vec3 b2) {
    float s = d.z >= 0.0 ? 1.0 : -1.0;
    float a = -1.0 / (s + d.z);
    float b = d.x * d.y * a;
    b1 = vec3(1.0 + s * d.x * d.x * a, s * b, -s * d.x);
    b2 = vec3(b, s + d.y * d.y * a, -d.y);
}

// The profile (over its peak) of a light with direction D, slot and angle psi toward
// unit ``out_dir`` (from the light to the point): bilinear in vertical and horizontal angle,
// 0 outside the vertical range.
float ies_factor(float slot, float psi, vec3 D, vec3 out_dir) {
    int base = int(slot) - 1;
    int nv = int(ies_at(base));
    int nh = int(ies_at(base + 1));
    int va = base + 2;
    int ha = va + nv;
    int ta = ha + nh;
    vec3 b1;
    vec3 b2;
    ies_basis(D, b1, b2);
    vec3 X = cos(psi) * b1 + sin(psi) * b2;
    vec3 Z = cross(X, D);
    float along = dot(out_dir, D);
    float x = dot(out_dir, X);
    float z = dot(out_dir, Z);
    float theta = degrees(atan(sqrt(x * x + z * z), along));   // exact near the axis, unlike acos
    if (theta < ies_at(va) || theta > ies_at(va + nv - 1)) {
        return 0.0;
    }
    int i = 0;
    float a = 0.0;
    if (nv > 1) {
        i = ies_find(va, nv, theta);
        float v0 = ies_at(va + i);
        a = (theta - v0) / (ies_at(va + i + 1) - v0);
    }
    int i1 = min(i + 1, nv - 1);
    float row0 = mix(ies_at(ta + i), ies_at(ta + i1), a);
    if (nh == 1) {
        return row0;
    }
    float phi = (x == 0.0 && z == 0.0) ? 0.0 : degrees(atan(z, x));
    phi = clamp(phi < 0.0 ? phi + 360.0 : phi, 0.0, 360.0);
    int j = ies_find(ha, nh, phi);
    float h0 = ies_at(ha + j);
    float b = clamp((phi - h0) / (ies_at(ha + j + 1) - h0), 0.0, 1.0);
    int r0 = ta + j * nv;
    int r1 = r0 + nv;
    row0 = mix(ies_at(r0 + i), ies_at(r0 + i1), a);
    float row1 = mix(ies_at(r1 + i), ies_at(r1 + i1), a);
    return mix(row0, row1, b);
}
