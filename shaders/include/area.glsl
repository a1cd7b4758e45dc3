// Lights with a size (lighteditor/scene/area_lights.py; docs/lighting-model.md, "Lights with a size"):
// a uniform emitter of radiance Le adds Le (kd tau_1(N) + ks tau_s(R)) at P, R = reflect(-V, N),
//     tau_n(w) = integral over the directions u that see the light, N.u > 0 and w.u > 0, of (w.u)^n.
// Every shape is a spherical polygon seen from P (straight 3D edges are great arcs), clipped to
// both hemispheres in 3D (Sutherland-Hodgman), then
//   tau_1: Lambert's formula, -1/2 sum_i (w.n_i) theta_i (n_i: the edge's outward side normal);
//   tau_n, integer n: Arvo's axial moments, by the recurrence tau_n = ((n-1) tau_(n-2) - S_(n-1)) / (n+1),
//     S_k = sum_i (w.n_i) E_i^k, E^k = integral over the edge's arc of (w.u)^k (its own two-term
//     recurrence), which telescopes to (n+1) tau_n = (b+1) tau_b - sum_(k = b+1, b+3 .. n-1) S_k
//     (b = n mod 2; tau_0 the solid angle);
//   a non-integer shininess: log tau_s is convex in s (Hoelder), so the closed forms at the four
//     integers around s bracket it (the chord above, the secants below), and so do the
//     principal representations of those four moments and of six (Markov-Krein: markov_krein,
//     markov_krein6); the estimate is the cubic through their logarithms, clamped into all three.
// Rects are exact polygons. A disk, a sphere's cap and a tube's end arcs lie between an inner
// and an outer polygon (vertices on the rim, and tangent lines there): the integrands are >= 0
// and the sets nest, so the shape's integral lies between theirs. The value drawn (weighed 1/3
// and 2/3, which cancels their leading error) is certified within AREA_TOL of it by that
// bracket, with more edges where the first do not (ring_terms, tube_terms: RING_EDGES,
// ARC_CHORDS); g_err and g_certified say what was certified. A sphere's diffuse term is exact
// (the cap's closed form with its horizon), and a disk's wherever it lies wholly above the
// horizon (its Lambert vector); a sphere's specular is exact where its cap lies wholly above
// both horizons (cap_moments: Funk-Hecke), its polygons elsewhere. A spot with a radius is a sphere
// shaped by its cone (shaped_sphere). The specular is skipped where a bound over the light's
// bounding cone says it is under SPEC_SKIP of that cone's weight (lobe_reaches). A rect, disk
// or sphere under POINT_LIMIT of its distance is its point limit where a bound on the
// integrand's second derivative proves it within POINT_TOL (flat_point_limit, cap_point_limit),
// and a small polygon's terms come from the small-region rule in the gnomonic chart, with its own
// bound (chart_bracket), where Lambert's and Arvo's sums would cancel in float32. Angles by atan2 (arc: llvmpipe's atan is off by 1e-5), never acos. Mirrored by reference/area_lights.py, which
// integrates over the light's surface instead.
#ifndef AREA_KINDS
#define AREA_KINDS 15
#endif
#ifndef AREA_SPEC
#define AREA_SPEC 1
#endif

#define AREA_MAXV 132          // a polygon's vertices: RING_EDGES' last, clipped twice
const float SPEC_SKIP = 1e-6;  // the specular is skipped where its bound is under this share of Le x the light's solid angle
// A disk's, a cap's and a tube's end arcs' polygons, inner and outer, refined until the bracket
// they give certifies the drawn value within AREA_TOL of it (half an 8-bit step is 4.46e-3 of a
// value at worst; the rest is float32's): 16, 48 and 128 edges around (a tube's arcs 4, 16, 60 each).
const float AREA_TOL = 4e-3;
const float POINT_TOL = 1e-3;   // a point limit or the small-region rule is taken where its bound is within this
const int RING_EDGES[3] = int[3](16, 48, 128);
const int ARC_CHORDS[3] = int[3](4, 16, 60);
#define AREA_RECT 0
#define AREA_DISK 1
#define AREA_SPHERE 2
#define AREA_TUBE 3
const float AREA_PI = 3.14159265358979;
const float POINT_LIMIT = 0.1;    // the point limit is tried where the light's size is under this of its distance

// The polygon being integrated, counter-clockwise seen from P: vertex i at g_c + g_poly[i]
// (relative to P). Kept as offsets from a centre so that the cross products of nearly parallel
// directions (a small or far light) lose nothing: v_i x v_j = c x (e_j - e_i) + e_i x e_j.
vec3 g_c;
vec3 g_poly[AREA_MAXV];
vec3 g_tmp[AREA_MAXV];
int g_n;
// What the last disk_terms, sphere_terms or tube_terms certified: |drawn - exact| <= g_err on
// (tau_1, tau_s) (in exact arithmetic), and whether that met AREA_TOL (tests read them).
vec2 g_err;
bool g_certified;

// atan2(y, x) to float32's precision (llvmpipe's own is off by about 1e-5 of its value, which
// Lambert's sum over a sliver near the horizon cancels into per cent): reduced to |t| <= tan(pi/8)
// by atan t = pi/4 + atan((t - 1)/(t + 1)), then its Taylor series to t^17 (remainder < 3e-9).
float arc(float y, float x) {
    float ay = abs(y);
    float ax = abs(x);
    bool swap = ay > ax;
    float t = swap ? ax / ay : ay / max(ax, 1e-38);       // in [0, 1]
    bool shift = t > 0.41421356;
    t = shift ? (t - 1.0) / (t + 1.0) : t;
    float t2 = t * t;
    float p = 1.0 / 17.0;
    p = p * t2 - 1.0 / 15.0;
    p = p * t2 + 1.0 / 13.0;
    p = p * t2 - 1.0 / 11.0;
    p = p * t2 + 1.0 / 9.0;
    p = p * t2 - 1.0 / 7.0;
    p = p * t2 + 1.0 / 5.0;
    p = p * t2 - 1.0 / 3.0;
    float a = t + t * t2 * p;
    a = shift ? a + 0.78539816339745 : a;
    a = swap ? 1.5707963267949 - a : a;
    a = x < 0.0 ? AREA_PI - a : a;
    return y < 0.0 ? -a : a;
}

// g_poly clipped to w.x >= 0.
void clip_poly(vec3 w) {
    int m = 0;
    float dc = dot(g_c, w);
    for (int i = 0; i < g_n; ++i) {
        vec3 p = g_poly[i];
        vec3 q = g_poly[i + 1 < g_n ? i + 1 : 0];
        float dp = dc + dot(p, w);
        float dq = dc + dot(q, w);
        if (dp >= 0.0 && m < AREA_MAXV) {
            g_tmp[m++] = p;
        }
        if ((dp >= 0.0) != (dq >= 0.0) && m < AREA_MAXV) {
            g_tmp[m++] = p + (q - p) * (dp / (dp - dq));
        }
    }
    for (int i = 0; i < m; ++i) {
        g_poly[i] = g_tmp[i];
    }
    g_n = m;
}

// v_i x v_j for offsets e_i, e_j from g_c.
vec3 edge_cross(vec3 ei, vec3 ej) {
    return cross(g_c, ej - ei) + cross(ei, ej);
}

// Lambert's formula: tau_1(w) of g_poly (clipped to w.x >= 0).
float lambert(vec3 w) {
    float t = 0.0;
    if (g_n < 3) {
        return 0.0;
    }
    vec3 e = g_poly[0];
    float l = length(g_c + e);
    for (int i = 0; i < g_n; ++i) {
        vec3 f = g_poly[i + 1 < g_n ? i + 1 : 0];
        float lf = length(g_c + f);
        vec3 c = edge_cross(e, f);
        float cl = length(c);
        if (cl > 0.0) {
            t += arc(cl / (l * lf), dot(g_c + e, g_c + f) / (l * lf)) * dot(w, c) / cl;
        }
        e = f;
        l = lf;
    }
    return max(-0.5 * t, 0.0);
}

// The solid angle of g_poly (Van Oosterom and Strackee over a fan, signed: any simple polygon;
// the triple product from the offsets' differences).
float solid_angle() {
    float t = 0.0;
    vec3 ea = g_poly[0];
    vec3 a = g_c + ea;
    float la = length(a);
    vec3 eb = g_poly[1];
    vec3 b = g_c + eb;
    float lb = length(b);
    for (int i = 2; i < g_n; ++i) {
        vec3 ec = g_poly[i];
        vec3 c = g_c + ec;
        float lc = length(c);
        float triple = dot(a, cross(eb - ea, ec - ea));
        float den = la * lb * lc + dot(a, b) * lc + dot(b, c) * la + dot(c, a) * lb;
        t += 2.0 * arc(-triple, den);
        eb = ec;
        b = c;
        lb = lc;
    }
    return t;
}

// Integer moments of g_poly about w from the telescoped recurrence: with `both`, tau_lo ..
// tau_(lo+3) (lo >= 0: what a non-integer exponent's bracket needs) in .xyzw and tau_(lo+4),
// tau_(lo+5) in `more`; else tau_hi in .x.
vec4 moments(vec3 w, int lo, int hi, bool both, out vec2 more) {
    vec4 tau = vec4(0.0);
    more = vec2(0.0);
    if (g_n < 3) {
        return tau;
    }
    float omega = solid_angle();
    // U_n = (n+1) tau_n: U_n = U_(n-2) - S_(n-1), U_(-1) = 0, U_0 = omega
    vec4 acc = vec4(0.0);                 // per wanted n: sum over edges of (w.n_i) sum_k E_i^k
    vec2 acc2 = vec2(0.0);                // .. for n = lo+4, lo+5
    vec3 e = g_poly[0];
    for (int i = 0; i < g_n; ++i) {
        vec3 f = g_poly[i + 1 < g_n ? i + 1 : 0];
        vec3 u = normalize(g_c + e);
        vec3 v = normalize(g_c + f);
        vec3 c = edge_cross(e, f);
        float cl = length(c);
        e = f;
        if (cl <= 0.0) {
            continue;
        }
        vec3 nrm = c / cl;                                 // the edge's side normal (outward)
        float T = arc(length(cross(u, v)), dot(u, v));
        vec3 tang = cross(nrm, u);                         // the arc's unit tangent at u
        float a = dot(w, u);
        float b = dot(w, tang);
        float wn = dot(w, nrm);
        float c2 = a * a + b * b;
        float cT = cos(T);
        float sT = sin(T);
        float fT = a * cT + b * sT;
        float dT = -a * sT + b * cT;
        // E^0, E^1 and the powers f^(k-1) at both ends, stepped together
        float e_even = T;                                  // E^0
        float e_odd = a * sT + b * (1.0 - cT);             // E^1
        float sum_even = e_even;                           // sum of E^0, E^2, ..
        float sum_odd = e_odd;                             // sum of E^1, E^3, ..
        float pT_even = fT;                                // f^(k-1) at T for the next even k (k = 2)
        float p0_even = a;
        float pT_odd = fT * fT;                            // for the next odd k (k = 3)
        float p0_odd = a * a;
        int top = both ? lo + 4 : hi - 1;                  // the largest k wanted
        if (!both) {                                       // one parity's chain only: k = top, top - 2, ..
            if (top < 0) {
                continue;
            }
            int par = top & 1;
            float e = par == 0 ? e_even : e_odd;
            float sum = e;
            float pT = par == 0 ? pT_even : pT_odd;
            float p0 = par == 0 ? p0_even : p0_odd;
            for (int k = par + 2; k <= top; k += 2) {
                e = (float(k - 1) * c2 * e - (pT * dT - p0 * b)) / float(k);
                sum += e;
                pT *= fT * fT;
                p0 *= a * a;
            }
            acc.x += wn * sum;
            continue;
        }
        // k = n - 1 for n = lo .. lo+3 (both) or n = hi
        if (both) {
            for (int q = 0; q < 4; ++q) {
                int k = lo + q - 1;
                if (k == 0) acc[q] += wn * sum_even;
                if (k == 1) acc[q] += wn * sum_odd;
            }
        } else {
            if (top == 0) acc.x += wn * sum_even;
            if (top == 1) acc.x += wn * sum_odd;
        }
        for (int k = 2; k <= top; ++k) {
            if ((k & 1) == 0) {
                e_even = (float(k - 1) * c2 * e_even - (pT_even * dT - p0_even * b)) / float(k);
                sum_even += e_even;
                pT_even *= fT * fT;
                p0_even *= a * a;
            } else {
                e_odd = (float(k - 1) * c2 * e_odd - (pT_odd * dT - p0_odd * b)) / float(k);
                sum_odd += e_odd;
                pT_odd *= fT * fT;
                p0_odd *= a * a;
            }
            float s = (k & 1) == 0 ? sum_even : sum_odd;
            if (both) {
                for (int q = 0; q < 4; ++q) {
                    if (lo + q - 1 == k) acc[q] += wn * s;
                }
                for (int q = 0; q < 2; ++q) {
                    if (lo + q + 3 == k) acc2[q] += wn * s;
                }
            } else if (k == top) {
                acc.x += wn * s;
            }
        }
    }
    if (both) {
        for (int q = 0; q < 4; ++q) {
            int n = lo + q;
            tau[q] = n == 0 ? omega : ((n & 1) == 0 ? omega - acc[q] : -acc[q]) / float(n + 1);
        }
        for (int q = 0; q < 2; ++q) {
            int n = lo + 4 + q;
            more[q] = max(((n & 1) == 0 ? omega - acc2[q] : -acc2[q]) / float(n + 1), 0.0);
        }
    } else {
        tau.x = hi == 0 ? omega : ((hi & 1) == 0 ? omega - acc.x : -acc.x) / float(hi + 1);
    }
    return max(tau, vec4(0.0));
}

vec3 bracket(vec4 t, vec2 more, float s);
vec2 markov_krein(vec4 m, float q, bool gauss_low);
vec2 markov_krein6(vec4 m, vec2 more, float q, bool gauss_low);

// tau_s(w) of g_poly (clipped to both hemispheres), any s > 0; for a non-integer s, (lower,
// estimate, upper) of the bracket in .xyz (an integer: all three the closed form).
vec3 lobe(vec3 w, float s) {
    float a = floor(s);
    vec2 more;
    if (s == a) {
        float t = moments(w, 0, int(a), false, more).x;
        return vec3(t);
    }
    int lo = a >= 1.0 ? int(a) - 1 : 0;
    vec4 t = moments(w, lo, 0, true, more);
    return bracket(t, more, s);
}

// The 2-point Gauss rule of a measure on [0, 1] with moments m.x .. m.w: nodes x, weights wt;
// false where float32 cannot resolve it (relative variance under 3e-3) or it falls outside.
bool gauss2(vec4 m, out vec2 x, out vec2 wt) {
    x = vec2(0.0);
    wt = vec2(0.0);
    float var = m.x * m.z - m.y * m.y;                 // m0 m2 - m1^2 >= 0 (Cauchy-Schwarz)
    if (!(m.x > 0.0) || !(var >= 3e-3 * m.y * m.y)) {
        return false;
    }
    // the nodes are the roots of x^2 + b x + c, orthogonal to 1 and x
    float b = (m.y * m.z - m.x * m.w) / var;
    float c = (m.y * m.w - m.z * m.z) / var;
    float disc = b * b - 4.0 * c;
    if (!(disc > 0.0)) {
        return false;
    }
    x.y = 0.5 * (-b + sqrt(disc));
    x.x = c / x.y;                                     // the product of the roots: no cancellation
    wt.y = (m.y - m.x * x.x) / (x.y - x.x);
    wt.x = m.x - wt.y;
    return x.x > 0.0 && x.y < 1.0 && wt.x > 0.0 && wt.y > 0.0;
}

// Markov-Krein (Karlin and Studden 1966, ch. IV): over all measures on [0, 1] with the moments
// m.x .. m.w (tau_lo .. tau_(lo+3): x^lo times the lobe's measure), the integral of x^q, whose
// fourth derivative has one sign on (0, 1), is least and largest at the two principal
// representations: the 2-point Gauss rule (exact to degree 3) and the Lobatto rule with nodes
// 0, 1 and one between. q in (1, 2) (`gauss_low`): the fourth derivative is > 0, Gauss below,
// Lobatto above; q in (0, 1): the other way. In logs, (lower, upper); (-inf, +inf) where the
// moments are too near a single point's to resolve in float32 (relative variance under 3e-3,
// where the log-convex bracket is under 1.5e-3 wide) or a rule's nodes or weights fall outside.
vec2 markov_krein(vec4 m, float q, bool gauss_low) {
    const vec2 none = vec2(-3.0e38, 3.0e38);
    vec2 x, wt;
    if (!gauss2(m, x, wt)) {
        return none;
    }
    // Lobatto: x(1 - x) times the measure has moments m1 - m2, m2 - m3; its one node is xi
    float d1 = m.y - m.z;
    float d2 = m.z - m.w;
    float xi = d2 / d1;
    if (!(d1 > 0.0 && xi > 0.0 && xi < 1.0)) {
        return none;
    }
    float wx = d1 / (xi * (1.0 - xi));
    float wone = m.y - wx * xi;                        // the weight at 1 (at 0: m0 - wone - wx)
    if (!(wone >= 0.0 && m.x - wone - wx >= 0.0)) {
        return none;
    }
    float g = log(wt.x * pow(x.x, q) + wt.y * pow(x.y, q));
    float l = log(max(wone + wx * pow(xi, q), 1e-37));
    // widened by 2e-4 of the value: float32's rounding of the moments moves the rules' values by
    // up to 7e-5 of it near the variance's threshold (tests/test_shininess_bracket.py)
    return (gauss_low ? vec2(g, l) : vec2(l, g)) + vec2(-2e-4, 2e-4);
}

// The same with six moments (m, then tau_(lo+4), tau_(lo+5) in `more`): the 3-point Gauss rule
// (exact to degree 5) and the Lobatto rule with nodes 0, 1 and two between; x^q's sixth
// derivative has the fourth's sign, so they bound it the same way round, far tighter at small s.
vec2 markov_krein6(vec4 m, vec2 more, float q, bool gauss_low) {
    const vec2 none = vec2(-3.0e38, 3.0e38);
    float var = m.x * m.z - m.y * m.y;
    if (!(m.x > 0.0) || !(var >= 3e-3 * m.y * m.y)) {
        return none;
    }
    // Gauss: x^3 + c2 x^2 + c1 x + c0 orthogonal to 1, x, x^2: the Hankel system H c = -(m3, m4, m5),
    // by Cholesky (H is positive definite; Cramer's determinants cancel to nothing in float32)
    float h00 = m.x, h10 = m.y, h20 = m.z, h11 = m.z, h21 = m.w, h22 = more.x;
    float l00 = sqrt(h00);
    float l10 = h10 / l00;
    float l20 = h20 / l00;
    float d11 = h11 - l10 * l10;
    if (!(d11 > 0.0)) {
        return none;
    }
    float l11 = sqrt(d11);
    float l21 = (h21 - l20 * l10) / l11;
    float d22 = h22 - l20 * l20 - l21 * l21;
    if (!(d22 > 0.0)) {
        return none;
    }
    float l22 = sqrt(d22);
    float y0 = -m.w / l00;
    float y1 = (-more.x - l10 * y0) / l11;
    float y2 = (-more.y - l20 * y0 - l21 * y1) / l22;
    float c2 = y2 / l22;
    float c1 = (y1 - l21 * c2) / l11;
    float c0 = (y0 - l10 * c1 - l20 * c2) / l00;
    // its three real roots (trigonometric), each polished by a Newton step
    float p = c1 - c2 * c2 / 3.0;
    float r = sqrt(max(-p / 3.0, 0.0));
    if (!(p < 0.0)) {
        return none;
    }
    float qq = 2.0 * c2 * c2 * c2 / 27.0 - c2 * c1 / 3.0 + c0;
    float ca = clamp(1.5 * qq / (p * r), -1.0, 1.0);
    float th = atan(sqrt(max(1.0 - ca * ca, 0.0)), ca) / 3.0;
    vec3 x = 2.0 * r * cos(vec3(th, th - 2.0943951, th - 4.1887902)) - c2 / 3.0;
    for (int k = 0; k < 3; ++k) {
        float f = ((x[k] + c2) * x[k] + c1) * x[k] + c0;
        float df = (3.0 * x[k] + 2.0 * c2) * x[k] + c1;
        x[k] -= df != 0.0 ? f / df : 0.0;
    }
    float g = 0.0;
    for (int k = 0; k < 3; ++k) {
        float xj = x[(k + 1) % 3];
        float xk = x[(k + 2) % 3];
        float wk = (m.z - (xj + xk) * m.y + xj * xk * m.x) / ((x[k] - xj) * (x[k] - xk));
        if (!(x[k] > 0.0 && x[k] < 1.0 && wk > 0.0)) {
            return none;
        }
        g += wk * pow(x[k], q);
    }
    // Lobatto: the 2-point Gauss rule of x(1 - x) times the measure gives the nodes between
    vec2 xi, v;
    if (!gauss2(vec4(m.y - m.z, m.z - m.w, m.w - more.x, more.x - more.y), xi, v)) {
        return none;
    }
    vec2 wx = v / (xi * (1.0 - xi));
    float wone = m.y - dot(wx, xi);
    if (!(wone >= 0.0 && m.x - wone - wx.x - wx.y >= 0.0)) {
        return none;
    }
    float l = log(max(wone + wx.x * pow(xi.x, q) + wx.y * pow(xi.y, q), 1e-37));
    g = log(max(g, 1e-37));
    return (gauss_low ? vec2(g, l) : vec2(l, g)) + vec2(-2e-4, 2e-4);
}

// The log-convex bracket of tau_s (non-integer s) from the four integer moments around it,
// tau_lo .. tau_(lo+3) in t (lo = floor(s) - 1, or 0 below 1): (lower, estimate, upper).
vec3 bracket(vec4 t, vec2 more, float s) {
    float a = floor(s);
    int lo = a >= 1.0 ? int(a) - 1 : 0;
    vec4 l = log(max(t, vec4(1e-37)));
    float x = s - float(lo);                  // s in units from lo: between 1 and 2 (or 0 and 1 from 0)
    // the bracket from log-convexity
    float up, low;
    if (a >= 1.0) {                           // lo = a-1: chord over (1, 2), secants (0, 1) and (2, 3)
        float lam = x - 1.0;
        up = mix(l.y, l.z, lam);
        low = max(l.y + lam * (l.y - l.x), l.z + (lam - 1.0) * (l.w - l.z));
    } else {                                  // 0 < s < 1: chord over (0, 1), the secant (1, 2)
        up = mix(l.x, l.y, x);
        low = l.y + (x - 1.0) * (l.z - l.y);
    }
    // and Markov-Krein's: no measure on [0, 1] with these four moments gives more or less
    for (int k = 0; k < 2; ++k) {
        vec2 mk = k == 0 ? markov_krein(t, x, a >= 1.0) : markov_krein6(t, more, x, a >= 1.0);
        if (mk.x <= up && mk.y >= low) {      // (they meet but for float32's rounding)
            low = max(low, mk.x);
            up = min(up, mk.y);
        }
    }
    // the cubic through the four logarithms at 0, 1, 2, 3 (in units from lo)
    float c0 = -(x - 1.0) * (x - 2.0) * (x - 3.0) / 6.0;
    float c1 = x * (x - 2.0) * (x - 3.0) / 2.0;
    float c2 = -x * (x - 1.0) * (x - 3.0) / 2.0;
    float c3 = x * (x - 1.0) * (x - 2.0) / 6.0;
    float est = clamp(c0 * l.x + c1 * l.y + c2 * l.z + c3 * l.w, low, up);
    return exp(vec3(low, est, up));
}

// (tau_1, tau_s) of the polygon in g_poly, clipped to both hemispheres: the diffuse in d, the
// specular's bracket in t (lower, estimate, upper: all three the closed form for an integer s).
// The small-region rule (docs/lighting-model.md, "A small light"). In the gnomonic chart about
// l = g_c / |g_c| (u = the tangent part of a direction over its l component: straight edges stay
// straight, and so do both horizons, N.l + n.u >= 0 and R.l + r.u >= 0), tau_1 and tau_s are the
// integrals over the clipped polygon of F = a q, a = N.l + n.u, q = (1 + |u|^2)^-2, and of
// a^s (1 + |u|^2)^-(s + 3) / 2, a = R.l + r.u. Taken at the polygon's centroid u0 times its area
// (the first-order term integrates to nothing about the centroid), each is within M J / 2,
// J = the integral of |u - p|^2 over it (p any point: the vertices' mean) and M a bound of F's
// second derivative along any line inside it (every vertex within U of the origin: |u| <= U):
//   tau_1: 8 |n| U + 4 max a (1 + 6 U^2);
//   tau_s: s |s - 1| max a^(s-2) |r|^2 + 4 k s max a^(s-1) |r| U + max a^s (2k + 4k (k+1) U^2), k = (s + 3) / 2.
// A small light's terms come from it where every vertex is within CHART_MAX of l and the bounds
// are under a quarter of AREA_TOL: near a horizon and where the lobe's tail crosses a light
// subtending a thousandth of a radian, Lambert's and Arvo's sums cancel in float32 to per cent of
// what the light gives a surface facing it; these sums carry no such cancellation.
const float CHART_MAX = 0.05;
vec2 g_u[AREA_MAXV];
bool g_small;                  // the light's ball within CHART_MAX of its distance: the rule is tried at all

// g_u's first n vertices clipped to a + b.u >= 0 (in place, through g_tmp); the count left.
int clip_chart(int n, float a, vec2 b) {
    int m = 0;
    for (int i = 0; i < n; ++i) {
        vec2 p = g_u[i];
        vec2 q = g_u[i + 1 < n ? i + 1 : 0];
        float dp = a + dot(b, p);
        float dq = a + dot(b, q);
        if (dp >= 0.0 && m < AREA_MAXV) {
            g_tmp[m++].xy = p;
        }
        if ((dp >= 0.0) != (dq >= 0.0) && m < AREA_MAXV) {
            g_tmp[m++].xy = p + (q - p) * (dp / (dp - dq));
        }
    }
    for (int i = 0; i < m; ++i) {
        g_u[i] = g_tmp[i].xy;
    }
    return m;
}

// Area, centroid and (an upper bound of) the second moment about the centroid of g_u's first n
// vertices; U their largest |u|; (lo, hi) of a + b.u over them.
vec4 chart_moments(int n, float a, vec2 b, out float U, out vec2 range) {
    vec2 p = vec2(0.0);
    for (int i = 0; i < n; ++i) {
        p += g_u[i];
    }
    p /= float(max(n, 1));
    float A = 0.0;
    vec2 m1 = vec2(0.0);
    float J = 0.0;
    U = 0.0;
    range = vec2(1e30, -1e30);
    for (int i = 0; i < n; ++i) {
        vec2 x = g_u[i] - p;
        vec2 y = g_u[i + 1 < n ? i + 1 : 0] - p;
        float cr = x.x * y.y - x.y * y.x;
        A += cr;
        m1 += cr * (x + y);
        J += cr * (dot(x, x) + dot(x, y) + dot(y, y));
        U = max(U, length(g_u[i]));
        float v = a + dot(b, g_u[i]);
        range = vec2(min(range.x, v), max(range.y, v));
    }
    if (n < 3 || A == 0.0) {
        return vec4(0.0);
    }
    return vec4(0.5 * abs(A), p + m1 / (3.0 * A), abs(J) / 12.0);
}

// The largest x^e over x in [lo, hi], lo >= 0 (infinite where e < 0 and lo = 0).
float pow_max(vec2 range, float e) {
    return e >= 0.0 ? pow(range.y, e) : (range.x > 0.0 ? pow(range.x, e) : 1e30);
}

// g_poly's terms by the small-region rule, where it applies: diffuse and specular brackets
// (lo, value, hi). False where g_poly is not small enough or the bounds too wide. Pass 0 clips
// to N's horizon and gives tau_1, pass 1 clips that to R's and gives tau_s.
bool chart_bracket(vec3 N, vec3 R, float s, bool spec, out vec3 d, out vec3 t) {
    d = vec3(0.0);
    t = vec3(0.0);
    float dc = length(g_c);
    vec3 l = g_c / dc;
    vec3 t1 = normalize(abs(l.x) < 0.9 ? cross(l, vec3(1.0, 0.0, 0.0)) : cross(l, vec3(0.0, 0.0, 1.0)));
    vec3 t2 = cross(l, t1);
    for (int i = 0; i < g_n; ++i) {
        float z = dc + dot(l, g_poly[i]);
        if (z <= 0.0) {
            return false;
        }
        g_u[i] = vec2(dot(t1, g_poly[i]), dot(t2, g_poly[i])) / z;
        if (dot(g_u[i], g_u[i]) > CHART_MAX * CHART_MAX) {
            return false;
        }
    }
    int m = g_n;
    vec2 e = vec2(0.0);
    for (int pass = 0; pass < 2; ++pass) {
        if (pass == 1 && (!spec || m < 3)) {
            break;
        }
        vec3 w = pass == 0 ? N : R;
        float a = dot(w, l);
        vec2 b = vec2(dot(w, t1), dot(w, t2));
        m = clip_chart(m, a, b);
        float U;
        vec2 range;
        vec4 mo = chart_moments(m, a, b, U, range);
        float q = 1.0 + dot(mo.yz, mo.yz);
        float bl = length(b);
        float x = max(a + dot(b, mo.yz), 0.0);
        float val, M;
        if (pass == 0) {
            val = mo.x * x / (q * q);
            M = 8.0 * bl * U + 4.0 * max(range.y, 0.0) * (1.0 + 6.0 * U * U);
        } else {
            float k = 0.5 * (s + 3.0);
            val = mo.x > 0.0 ? mo.x * pow(x, s) * pow(q, -k) : 0.0;
            M = s * abs(s - 1.0) * pow_max(range, s - 2.0) * bl * bl + 4.0 * k * s * pow_max(range, s - 1.0) * bl * U
              + pow_max(range, s) * (2.0 * k + 4.0 * k * (k + 1.0) * U * U);
        }
        e[pass] = mo.x > 0.0 ? 0.5 * mo.w * M : 0.0;
        vec3 br = vec3(max(val - e[pass], 0.0), val, val + e[pass]);
        if (pass == 0) {
            d = br;
        } else {
            t = br;
        }
    }
    vec3 err = g_kd * e.x + g_ks * e.y;
    vec3 lim = POINT_TOL * (g_kd * d.x + g_ks * t.x);
    return all(lessThanEqual(err, lim));
}

// g_poly's terms: diffuse and specular brackets (lo, value, hi) (consumes g_poly). By the
// small-region rule where it applies, else the closed forms (the diffuse exact, the specular's
// bracket only for a non-integer shininess).
void poly_bracket(vec3 N, vec3 R, float s, bool spec, out vec3 d, out vec3 t) {
    if (g_small && chart_bracket(N, R, s, spec, d, t)) {
        return;
    }
    clip_poly(N);
    d = vec3(lambert(N));
    t = vec3(0.0);
    if (spec && g_n >= 3) {
        clip_poly(R);
        t = lobe(R, s);
    }
}

// A shape between an inner polygon's terms (di, ti) and an outer one's (dout, tout): its own lie
// between the inner's lower and the outer's upper (the integrands are >= 0 and the sets nest).
// The drawn value is wi x inner + (1 - wi) x outer, held in that bracket; g_err is its distance
// to the bracket's farther end.
vec2 nested(vec3 di, vec3 ti, vec3 dout, vec3 tout, float wi) {
    vec2 low = vec2(min(di.x, dout.x), min(ti.x, tout.x));     // (float32 may swap what nests by a rounding)
    vec2 up = vec2(max(di.z, dout.z), max(ti.z, tout.z));
    vec2 est = clamp(vec2(mix(dout.y, di.y, wi), mix(tout.y, ti.y, wi)), low, up);
    g_err = max(est - low, up - est);
    return est;
}

// Whether g_err on the terms v certifies them: Le (kd tau_1 + ks tau_s) within AREA_TOL of the
// least value the bracket allows, in every channel, but for the floor (area_floor: float32's
// cancellations and the specular lobe_reaches skips lie under it).
bool within(vec2 v, float base, float tol) {
    vec3 e = g_kd * g_err.x + g_ks * g_err.y;
    vec3 a = tol * (g_kd * (v.x - g_err.x) + g_ks * (v.y - g_err.y)) + (g_kd + g_ks) * base;
    return all(lessThanEqual(e, a));
}

bool certifies(vec2 v, float base) {
    return within(v, base, AREA_TOL);
}

// The floor of a light inside the ball of radius e about c (relative to P): 2e-6 pi sin^2 of the
// ball's cone, a millionth of what a surface facing the light gets from it, over what a lobe
// lobe_reaches skips (under SPEC_SKIP of the cone's solid angle, at most 2 pi sin^2) and what
// float32 cancels near a horizon (the terms' rounding: a few 1e-7 of that).
float area_floor(vec3 c, float e) {
    float q = min(e * e / dot(c, c), 1.0);
    return 2.0 * SPEC_SKIP * AREA_PI * q;
}

// A regular n-gon: centre o (g_c), vertices o + x cos + y sin (counter-clockwise seen from P for
// the right x, y).
void ngon(vec3 o, vec3 x, vec3 y, int n) {
    g_c = o;
    for (int k = 0; k < n; ++k) {
        float phi = 2.0 * AREA_PI * float(k) / float(n);
        g_poly[k] = x * cos(phi) + y * sin(phi);
    }
    g_n = n;
}

// The cosine of the angle from unit w to a direction within beta of unit l (x = w.l), at its
// least and its largest: cos(theta + beta) and cos(max(theta - beta, 0)).
vec2 cone_range(float x, float sin_b, float cos_b) {
    float y = sqrt(max(1.0 - x * x, 0.0));
    return vec2(x * cos_b - y * sin_b, x >= cos_b ? 1.0 : x * cos_b + y * sin_b);
}

// Whether the specular lobe about R can matter for a light inside the ball of radius e about c
// (relative to P): its largest value over the ball's cone, times that cone's solid angle, is
// at least SPEC_SKIP of the cone's solid angle (a bound: the light's directions lie in the cone).
bool lobe_reaches(vec3 c, float e, vec3 R, float s) {
    float d = length(c);
    if (e >= d) {
        return true;
    }
    float sin_b = e / d;
    float m = cone_range(dot(R, c) / d, sin_b, sqrt(1.0 - sin_b * sin_b)).y;   // the nearest direction's
    return m > 0.0 && s * log(m) > log(SPEC_SKIP);                            // (1: R inside the cone)
}

// The exact diffuse term of a uniform cap of sin(half angle)^2 sin2 about unit axis A: the
// projected solid angle, with its horizon (Snyder 1996; the form of Lagarde and de Rousiers 2014).
float cap_diffuse(vec3 N, vec3 A, float sin2) {
    float ct = dot(N, A);
    if (ct * ct > sin2) {
        return AREA_PI * sin2 * max(ct, 0.0);
    }
    float st = sqrt(max(1.0 - ct * ct, 0.0));
    float x = sqrt(max(1.0 / sin2 - 1.0, 0.0));
    float y = -x * ct / max(st, 1e-30);
    float sy = sqrt(max(1.0 - y * y, 0.0));
    float v = (ct * arc(sy, y) - x * st * sy) * sin2 + arc(st * sy, x);
    return max(v, 0.0);
}

// Integer moments tau_n(R) = integral of (R.u)^n over a cap of 1 - cos(alpha) = y about A,
// x = R.A, for a cap wholly in R.u >= 0 (dot(R, A) >= sin(alpha)), by Funk-Hecke: t^n is the
// Legendre sum of a_(n,l) P_l(t) (l = n, n-2, ..), a cap integrates P_l(R.u) to
// P_l(x) 2 pi Q_l with Q_l = integral from cos(alpha) to 1 of P_l = (P_(l-1) - P_(l+1))(cos alpha) / (2l + 1),
// exact. a_(n, n mod 2) = 1 / (n + 1) or 3 / (n + 2), a_(n,l+2) / a_(n,l) = (2l+5)(n-l) / ((2l+1)(n+l+3));
// P_l(cos alpha) kept as 1 - delta_l (delta_(l+1) = ((2l+1)(y + delta_l (1 - y)) - l delta_(l-1)) / (l+1)),
// so a small cap loses nothing to 1 - cos(alpha). With `both`, n = lo .. lo+3 in .xyzw and lo+4,
// lo+5 in `more`; else n = hi in .x.
// Each result is clamped to the cap's solid angle times the lobe's least and largest values over it.
vec4 cap_moments(float x, float y, float sin_a, int lo, int hi, bool both, out vec2 more) {
    ivec4 n = both ? ivec4(lo, lo + 1, lo + 2, lo + 3) : ivec4(hi);
    ivec2 n2 = ivec2(lo + 4, lo + 5);                  // `more` (with `both`)
    int top = both ? lo + 5 : hi;
    vec4 a = vec4(0.0);
    for (int q = 0; q < 4; ++q) {
        a[q] = (n[q] & 1) == 0 ? 1.0 / float(n[q] + 1) : 3.0 / float(n[q] + 2);
    }
    vec2 a2 = vec2(0.0);
    for (int q = 0; q < 2; ++q) {
        a2[q] = (n2[q] & 1) == 0 ? 1.0 / float(n2[q] + 1) : 3.0 / float(n2[q] + 2);
    }
    vec4 total = vec4(0.0);
    vec2 total2 = vec2(0.0);
    float pm = 1.0, pl = 1.0;            // P_(l-1)(x), P_l(x)
    float dm = 0.0, d = 0.0;             // delta_(l-1), delta_l
    for (int l = 0; l <= top; ++l) {
        float pn = l == 0 ? x : (float(2 * l + 1) * x * pl - float(l) * pm) / float(l + 1);
        float dn = l == 0 ? y : (float(2 * l + 1) * (y + d * (1.0 - y)) - float(l) * dm) / float(l + 1);
        float Q = l == 0 ? y : (dn - dm) / float(2 * l + 1);
        for (int q = 0; q < 4; ++q) {
            if (l <= n[q] && ((n[q] - l) & 1) == 0) {
                total[q] += a[q] * pl * Q;
                a[q] *= float((2 * l + 5) * (n[q] - l)) / float((2 * l + 1) * (n[q] + l + 3));
            }
        }
        for (int q = 0; q < 2; ++q) {
            if (both && l <= n2[q] && ((n2[q] - l) & 1) == 0) {
                total2[q] += a2[q] * pl * Q;
                a2[q] *= float((2 * l + 5) * (n2[q] - l)) / float((2 * l + 1) * (n2[q] + l + 3));
            }
        }
        pm = pl;
        pl = pn;
        dm = d;
        d = dn;
    }
    float omega = 2.0 * AREA_PI * y;
    float cos_a = 1.0 - y;
    float sx = sqrt(max(1.0 - x * x, 0.0));
    float near = x * cos_a + sx * sin_a;             // cos(gamma - alpha), or 1 with R inside the cap
    if (x >= cos_a) {
        near = 1.0;
    }
    float far = max(x * cos_a - sx * sin_a, 0.0);    // cos(gamma + alpha)
    vec4 out_ = 2.0 * AREA_PI * total;
    for (int q = 0; q < 4; ++q) {
        float k = float(n[q]);
        out_[q] = clamp(out_[q], omega * (n[q] == 0 ? 1.0 : pow(far, k)), omega * (n[q] == 0 ? 1.0 : pow(near, k)));
    }
    more = 2.0 * AREA_PI * total2;
    for (int q = 0; q < 2; ++q) {
        float k = float(n2[q]);
        more[q] = clamp(more[q], omega * pow(far, k), omega * pow(near, k));
    }
    return out_;
}

const float W2 = 1.1548;               // |w''| <= W2 / r^2 along a line at distance r (2 / sqrt(3) = 1.15470)

// Resets what a point limit that did not certify left in g_err, g_certified.
bool not_certified() {
    g_err = vec2(0.0);
    g_certified = true;
    return false;
}

// The point limit of a flat light, centrally symmetric about c (relative to P, d = |c|): area A,
// P at height h > 0 in front of it, every point of it within rho of c, m2 the mean of |x - c|^2
// over it. tau ~ A h / d^3 (N.l, (R.l)^s), l = c / d, with a proven bound (docs/lighting-model.md,
// "The point limit"): over the light's area tau is the integral of F(x) = f(w(x)) h / |x - P|^3;
// the symmetry takes its first-order term away, and along any line of the light F is within
// M |x - c|^2 / 2 of its tangent, M = h / (d - rho)^5 (F2 + 6 F1 + 12 F0), F_k bounding
// r^k |f^(k)| over the light's cone of half angle asin(rho / d). Where that certifies, t and
// g_err are set and it returns true; a horizon cutting the cone (where the point's term is off
// at first order) or a bound too wide falls through to the shape's own terms.
bool flat_point_limit(vec3 c, float d, float h, float rho, float m2, float A, vec3 N, vec3 R, float s,
                      bool spec, out vec2 t) {
    t = vec2(0.0);
    if (rho >= d) {
        return false;
    }
    float sin_b = rho / d;
    float cos_b = sqrt(1.0 - sin_b * sin_b);
    vec3 l = c / d;
    vec2 nu = cone_range(dot(N, l), sin_b, cos_b);
    if (nu.y <= 0.0) {
        return true;                       // wholly behind P's horizon: nothing, exactly
    }
    vec2 mu = cone_range(dot(R, l), sin_b, cos_b);
    spec = spec && mu.y > 0.0;             // wholly behind R's: no specular, exactly
    if (nu.x <= 0.0 || (spec && mu.x <= 0.0)) {
        return false;
    }
    float q = d - rho;
    float k = 0.5 * m2 * A * h / (q * q * q * q * q);
    vec2 f0 = vec2(nu.y, 0.0);
    vec2 f1 = vec2(sqrt(1.0 - nu.x * nu.x), 0.0);
    vec2 f2 = vec2(W2, 0.0);
    t = A * h / (d * d * d) * vec2(dot(N, l), 0.0);
    if (spec) {
        float lo2 = 1.0 - mu.x * mu.x;
        f0.y = pow(mu.y, s);
        f1.y = s * pow_max(mu, s - 1.0) * sqrt(lo2);
        f2.y = s * abs(s - 1.0) * pow_max(mu, s - 2.0) * lo2 + W2 * s * pow_max(mu, s - 1.0);
        t.y = A * h / (d * d * d) * pow(dot(R, l), s);
    }
    g_err = k * (f2 + 6.0 * f1 + 12.0 * f0);
    g_certified = within(t, area_floor(c, rho), POINT_TOL);
    return g_certified || not_certified();
}

// A cap's specular at its point limit (the cap of half angle alpha about A wholly above both
// horizons, x = R.A, y = 1 - cos alpha): tau_s ~ 2 pi y x^s, with a proven bound: in polar
// coordinates about A the first-order term integrates to nothing, and along each great circle
// from A (|w'| = 1, w'' = -w) (R.w)^s is within gamma^2 / 2 of its tangent times the largest
// over the cap of F2 = s |s - 1| u^(s - 2) (1 - u^2) + s u^s; gamma^2 integrates over the cap to
// under pi alpha^4 / 2.
bool cap_point_limit(float x, float y, float sin_a, float cos_a, float s, float diff, float base, out float t) {
    vec2 mu = cone_range(x, sin_a, cos_a);
    t = 0.0;
    if (mu.x <= 0.0) {
        return false;
    }
    float alpha = arc(sin_a, cos_a);
    float f2 = s * abs(s - 1.0) * pow_max(mu, s - 2.0) * (1.0 - mu.x * mu.x) + s * pow(mu.y, s);
    t = 2.0 * AREA_PI * y * pow(x, s);
    g_err = vec2(0.0, 0.25 * AREA_PI * alpha * alpha * alpha * alpha * f2);
    g_certified = within(vec2(diff, t), base, POINT_TOL);
    return g_certified || not_certified();
}

vec2 rect_terms(AreaLight light, vec3 P, vec3 N, vec3 R, float s, bool spec) {
    vec3 c = light.position.xyz - P;
    vec3 ex = light.a.xyz;
    vec3 ey = light.b.xyz;
    vec3 n = cross(ex, ey);
    float area = 4.0 * length(n);
    n = normalize(n);
    float cl = -dot(n, c);                 // > 0: P is in front of the emitting side
    g_err = vec2(0.0);
    g_certified = true;
    if (cl <= 0.0) {
        return vec2(0.0);
    }
    float d = length(c);
    g_small = length(ex + ey) < CHART_MAX * d;
    spec = spec && lobe_reaches(c, length(ex + ey), R, s);
    vec2 t0;
    if (length(ex + ey) < d * POINT_LIMIT
        && flat_point_limit(c, d, cl, length(ex + ey), (dot(ex, ex) + dot(ey, ey)) / 3.0, area, N, R, s, spec, t0)) {
        return t0;
    }
    g_c = c;
    g_poly[0] = -ex - ey;
    g_poly[1] = ex - ey;
    g_poly[2] = ex + ey;
    g_poly[3] = -ex + ey;
    g_n = 4;
    vec3 diff;
    vec3 t;
    poly_bracket(N, R, s, spec, diff, t);
    g_err = vec2(max(diff.y - diff.x, diff.z - diff.y), max(t.y - t.x, t.z - t.y));
    g_certified = certifies(vec2(diff.y, t.y), area_floor(c, length(ex + ey)));
    return vec2(diff.y, t.y);
}

// A disk's Lambert vector in closed form (the form factors of a differential element parallel
// and perpendicular to a disk, Howell's catalogue, rearranged without cancellation): P at
// height h in front of the disk (centre c relative to P, normal n, radius r), rho from its
// axis; its diffuse term is N . F wherever the whole disk lies above P's horizon.
float disk_diffuse(vec3 c, vec3 n, float r, vec3 N) {
    float h = -dot(c, n);                   // > 0: in front
    vec3 radial = -c - h * n;               // from the axis to P, in the disk's plane
    float rho = length(radial);
    vec3 u = rho > 0.0 ? radial / rho : vec3(0.0);
    float r2 = r * r;
    float A = h * h + rho * rho + r2;
    float D = sqrt(max(A * A - 4.0 * r2 * rho * rho, 0.0));
    float f_par = r2 * (1.0 - 2.0 * rho * rho / (A + D)) / D;
    float f_perp = 2.0 * h * r2 * rho / (D * (A + D));
    return max(AREA_PI * (f_par * dot(N, -n) + f_perp * dot(N, -u)), 0.0);
}

// An n-gon about a disk (cap = false: centre o, its radii x and y) or a cap (true: unit axis o,
// x and y unit, tan_a the tangent of its half angle, the n-gon in its tangent plane, where the
// cap is a disk of radius tan_a and great arcs are lines), inscribed (vertices on the rim) or
// circumscribed (tangent lines at those points). A disk's vertices crowd toward angle phi0 by
// phi = phi0 + 2 atan(k tan(u / 2)), u in n equal steps (k = 1: regular), their spacing there k
// times the mean and 1/k opposite: any vertices on the rim make an inscribed polygon, and the
// tangent lines at them a circumscribed one.
void ring(bool cap, vec3 o, vec3 x, vec3 y, float tan_a, int n, bool outer, float phi0, float k) {
    if (cap) {
        float tan_p = tan_a * (outer ? 1.0 / cos(AREA_PI / float(n)) : 1.0);
        float cp = inversesqrt(1.0 + tan_p * tan_p);
        ngon(o * cp, x * (tan_p * cp), y * (tan_p * cp), n);
        return;
    }
    g_c = o;
    // the widest step, 4 atan(tan(pi / 2n) / k) opposite phi0, kept within a quarter turn (the
    // outer polygon's vertex there at most sqrt(2) of the radius out; past a half turn its
    // tangent lines would not meet)
    k = max(k, tan(0.5 * AREA_PI / float(n)) / 0.41421356);
    float prev = 0.0;
    for (int j = 0; j <= n; ++j) {
        float u = AREA_PI * float(j) / float(n);           // half of the step's angle
        float phi = phi0 + 2.0 * atan(k * sin(u), cos(u));
        if (!outer && j < n) {
            g_poly[j] = x * cos(phi) + y * sin(phi);
        } else if (outer && j > 0) {
            float mid = 0.5 * (prev + phi);
            g_poly[j - 1] = (x * cos(mid) + y * sin(mid)) / cos(0.5 * (phi - prev));
        }
        prev = phi;
    }
    g_n = n;
}

// A disk's or a cap's terms from its inscribed and circumscribed RING_EDGES-gons, weighed 1/3 and
// 2/3 (the weights that cancel their leading error), with more edges until their bracket
// certifies the value (g_certified; g_err its bound). diff >= 0: the diffuse term, known exactly.
vec2 ring_terms(bool cap, vec3 o, vec3 x, vec3 y, float tan_a, vec3 N, vec3 R, float s, bool spec,
                float diff, float base, float phi0, float k) {
    vec2 est = vec2(0.0);
    for (int level = 0; level < 3; ++level) {
        int n = RING_EDGES[level];
        vec3 di, dout, ti, tout;
        ring(cap, o, x, y, tan_a, n, false, phi0, k);
        poly_bracket(N, R, s, spec, di, ti);
        ring(cap, o, x, y, tan_a, n, true, phi0, k);
        poly_bracket(N, R, s, spec, dout, tout);
        est = nested(di, ti, dout, tout, 1.0 / 3.0);
        if (diff >= 0.0) {
            est.x = diff;
            g_err.x = 0.0;
        }
        g_certified = certifies(est, base);
        if (g_certified) {
            break;
        }
    }
    return est;
}

vec2 disk_terms(AreaLight light, vec3 P, vec3 N, vec3 R, float s, bool spec) {
    vec3 c = light.position.xyz - P;
    vec3 ex = light.a.xyz;
    vec3 ey = light.b.xyz;
    vec3 n = normalize(cross(ex, ey));
    float cl = -dot(n, c);
    g_err = vec2(0.0);
    g_certified = true;
    if (cl <= 0.0) {
        return vec2(0.0);
    }
    float d = length(c);
    float r = length(ex);
    g_small = r < CHART_MAX * d;
    spec = spec && lobe_reaches(c, r, R, s);
    vec2 t0;
    if (r < d * POINT_LIMIT && flat_point_limit(c, d, cl, r, 0.5 * r * r, AREA_PI * r * r, N, R, s, spec, t0)) {
        return t0;
    }
    vec3 Nt = N - dot(N, n) * n;
    float diff = -1.0;
    if (dot(N, c) >= r * length(Nt)) {      // the whole disk above P's horizon: its diffuse exactly
        diff = disk_diffuse(c, n, r, N);
        if (!spec) {
            return vec2(diff, 0.0);
        }
    }
    // the vertices crowd toward the rim's nearest point to P, spaced about as its distance from P
    // (what evens the slivers' share: theirs goes as the spacing cubed over the distance squared)
    vec3 radial = -c - dot(-c, n) * n;
    float rho = length(radial);
    float h = cl;
    float near = sqrt(h * h + (rho - r) * (rho - r));
    float far = sqrt(h * h + (rho + r) * (rho + r));
    float phi0 = atan(dot(radial, ey), dot(radial, ex));
    return ring_terms(false, c, ex, ey, 0.0, N, R, s, spec, diff, area_floor(c, r), phi0, sqrt(near / far));
}

vec2 sphere_terms(AreaLight light, vec3 P, vec3 N, vec3 R, float s, bool spec) {
    vec3 c = light.position.xyz - P;
    float r = light.a.w;
    float d = length(c);
    g_err = vec2(0.0);
    g_certified = true;
    if (d <= r) {
        return vec2(0.0);                  // inside the sphere: its surface emits outward
    }
    vec3 A = c / d;
    float sin_a = r / d;
    g_small = sin_a < CHART_MAX;
    float sin2 = sin_a * sin_a;
    float diff = cap_diffuse(N, A, sin2);
    float t = 0.0;
    if (spec && dot(N, A) > -sin_a && lobe_reaches(c, r, R, s)) {
        if (dot(N, A) >= sin_a && dot(R, A) >= sin_a) {
            // the cap wholly above both horizons: its point limit where proven, else its moments
            // exactly (Funk-Hecke)
            float y = sin2 / (1.0 + sqrt(1.0 - sin2));      // 1 - cos(alpha), without cancellation
            float x = dot(R, A);
            float cos_a = sqrt(1.0 - sin2);
            if (sin_a < POINT_LIMIT && cap_point_limit(x, y, sin_a, cos_a, s, diff, area_floor(c, r), t)) {
                return vec2(diff, t);
            }
            float a = floor(s);
            vec2 more;
            if (s == a) {
                t = cap_moments(x, y, sin_a, 0, int(a), false, more).x;
            } else {
                int lo = a >= 1.0 ? int(a) - 1 : 0;
                vec3 b = bracket(cap_moments(x, y, sin_a, lo, 0, true, more), more, s);
                t = b.y;
                g_err.y = max(b.y - b.x, b.z - b.y);
                g_certified = certifies(vec2(diff, t), area_floor(c, r));
            }
        } else {
            float cos_a = sqrt(1.0 - sin2);
            vec3 e1 = normalize(abs(A.x) < 0.9 ? cross(A, vec3(1.0, 0.0, 0.0)) : cross(A, vec3(0.0, 0.0, 1.0)));
            vec3 e2 = cross(e1, A);
            t = ring_terms(true, A, e1, e2, sin_a / cos_a, N, R, s, true, diff, area_floor(c, r), 0.0, 1.0).y;
        }
    }
    return vec2(diff, t);
}

// The front-facing side of a tube as a polygon: its silhouette lines (exact) and its end arcs,
// m steps each, as chords or (tangent.x for the end at -h, .y at +h) tangent lines,
// counter-clockwise seen from P.
void tube_poly(vec3 c, vec3 h, vec3 e1, vec3 e2, float r, float delta, int m, bvec2 tangent) {
    float step = 2.0 * delta / float(m);
    float k = 1.0 / cos(0.5 * step);
    int n = 0;
    g_c = c;
    for (int end = 0; end < 2; ++end) {
        vec3 o = end == 0 ? -h : h;
        float dir = end == 0 ? 1.0 : -1.0;
        float start = -dir * delta;
        g_poly[n++] = o + r * (e1 * cos(start) + e2 * sin(start));
        if (tangent[end]) {
            for (int j = 0; j < m; ++j) {
                float phi = start + dir * step * (float(j) + 0.5);
                g_poly[n++] = o + (r * k) * (e1 * cos(phi) + e2 * sin(phi));
            }
        } else {
            for (int j = 1; j < m; ++j) {
                float phi = start + dir * step * float(j);
                g_poly[n++] = o + r * (e1 * cos(phi) + e2 * sin(phi));
            }
        }
        g_poly[n++] = o + r * (e1 * cos(-start) + e2 * sin(-start));
    }
    g_n = n;
}

// A tube: its side's polygon with its end arcs inside and outside the true ones, refined until
// their bracket certifies the value. An end's chords lie inside the region P sees where P is
// between the end planes (a ray to a point of the end's disk enters the side first) and outside
// where P is beyond that end (the ray meets the disk first); its tangent lines the other way. Where
// both ends nest alike, chords and tangent lines are weighed 1/3 and 2/3 (the weights that cancel
// the slivers' leading error); where P is beyond an end, the bracket's middle is drawn.
vec2 tube_terms(AreaLight light, vec3 P, vec3 N, vec3 R, float s, bool spec) {
    vec3 c = light.position.xyz - P;
    vec3 h = light.a.xyz;
    float r = light.a.w;
    float hl = length(h);
    vec3 t = h / hl;
    vec3 p = -c;                           // P relative to the centre
    float z = dot(p, t);
    vec3 rho = p - z * t;
    float rl = length(rho);
    g_err = vec2(0.0);
    g_certified = true;
    if (rl <= r) {
        return vec2(0.0);                  // inside the tube's radius: its side faces away
    }
    g_small = hl + r < CHART_MAX * length(c);
    spec = spec && lobe_reaches(c, hl + r, R, s);
    vec3 e1 = rho / rl;
    vec3 e2 = cross(t, e1);
    float delta = atan(sqrt(rl * rl - r * r), r);
    bvec2 beyond = bvec2(z < -hl, z > hl);  // the inner polygon's tangent ends
    float wi = any(beyond) ? 0.5 : 1.0 / 3.0;
    float base = area_floor(c, hl + r);
    vec2 est = vec2(0.0);
    for (int level = 0; level < 3; ++level) {
        int m = ARC_CHORDS[level];
        vec3 di, dout, ti, tout;
        tube_poly(c, h, e1, e2, r, delta, m, beyond);
        poly_bracket(N, R, s, spec, di, ti);
        tube_poly(c, h, e1, e2, r, delta, m, not(beyond));
        poly_bracket(N, R, s, spec, dout, tout);
        est = nested(di, ti, dout, tout, wi);
        g_certified = certifies(est, base);
        if (g_certified) {
            break;
        }
    }
    return est;
}

// Le (kd tau_1 + ks tau_s) of one light with a size, its shape's terms `t`.
vec3 area_colour(AreaLight light, vec2 t) {
    return light.color.rgb * (g_kd * t.x + g_ks * t.y);
}

// A spot with a radius (Cycles 4.x: a sphere whose emission toward P along -w is the cone's
// factor of that direction, spot_light_attenuation of the sampled ray): where the whole cap's
// directions lie inside the inner cone or outside the outer one the factor is 1 or 0 over all of
// it (the sphere's exact terms times it); where the cone's edge crosses the cap, the cap is
// integrated in direction space, a polar rule about its axis (SPOT_RINGS Gauss-Legendre rings
// in the angle from the axis, SPOT_SPOKES equal steps around: exact for the periodic part).
#define SPOT_RINGS 8
#define SPOT_SPOKES 24
vec3 shaped_sphere(AreaLight l, vec3 P, vec3 N, vec3 R, float s, bool spec) {
    vec3 c = l.position.xyz - P;
    float r = l.a.w;
    float d = length(c);
    if (d <= r) {
        return vec3(0.0);
    }
    vec3 A = c / d;
    float sin_a = r / d;
    float cos_a = sqrt(1.0 - sin_a * sin_a);
    vec3 axis = l.a.xyz;
    vec4 cone = l.b;
    float cb = dot(-A, axis);                       // the centre's direction toward P against the axis
    float sb = sqrt(max(1.0 - cb * cb, 0.0));
    float c_near = cb * cos_a + sb * sin_a;         // cos(beta - alpha): the cap's nearest to the axis
    float c_far = cb * cos_a - sb * sin_a;          // cos(beta + alpha): its farthest
    if (sb <= sin_a && cb > 0.0) {
        c_near = 1.0;                               // the axis within the cap
    }
    if (c_far >= cone.y && cone.z != 0.0 || (cone.z == 0.0 && c_far >= cone.x)) {
        return area_colour(l, sphere_terms(l, P, N, R, s, spec));                 // all inside: 1
    }
    if (c_near <= cone.x) {
        return vec3(0.0);                                                          // all outside: 0
    }
    vec3 e1 = normalize(abs(A.x) < 0.9 ? cross(A, vec3(1.0, 0.0, 0.0)) : cross(A, vec3(0.0, 0.0, 1.0)));
    vec3 e2 = cross(A, e1);
    float alpha = atan(sin_a, cos_a);
    // Gauss-Legendre on [0, 1], 8 points
    const float X[8] = float[8](0.019855071751232, 0.101666761293187, 0.237233795041836, 0.408282678752175,
                                0.591717321247825, 0.762766204958164, 0.898333238706813, 0.980144928248768);
    const float WT[8] = float[8](0.050614268145189, 0.111190517226687, 0.156853322938943, 0.181341891689181,
                                 0.181341891689181, 0.156853322938943, 0.111190517226687, 0.050614268145189);
    vec2 t = vec2(0.0);
    for (int q = 0; q < SPOT_RINGS; ++q) {
        float rho = alpha * X[q];
        float w_ring = WT[q] * alpha * sin(rho) * (2.0 * AREA_PI / float(SPOT_SPOKES));
        float cr = cos(rho);
        float sr = sin(rho);
        for (int j = 0; j < SPOT_SPOKES; ++j) {
            float phi = (float(j) + 0.5) * 2.0 * AREA_PI / float(SPOT_SPOKES);
            vec3 w = cr * A + sr * (cos(phi) * e1 + sin(phi) * e2);
            float f = spot_factor(dot(-w, axis), cone);
            float nw = dot(N, w);
            if (f > 0.0 && nw > 0.0) {
                float rw = max(dot(R, w), 0.0);
                t += w_ring * f * vec2(nw, spec && rw > 0.0 ? pow(rw, s) : 0.0);
            }
        }
    }
    return area_colour(l, t);
}

bool area_spec() {
#if AREA_SPEC
    return max(max(g_ks.r, g_ks.g), g_ks.b) > 0.0;
#else
    return false;                       // no surface has a specular: compiled out
#endif
}

// Every light with a size at P, one loop per shape (the records sorted by shape; u_area_counts:
// how many of each; with CULLED the piece's list, sorted likewise: include/culling_pars.glsl),
// each compiled in only where the scene has that shape (AREA_KINDS: bit k for AREA_TYPES[k]):
// llvmpipe runs every inlined branch under a mask, so a shape's code costs even where no light
// has it.
#if CULLED
#define AREA_AT(i) get_area(light_index(first + (i)))
#else
#define AREA_AT(i) get_area(i)
#endif
vec3 area_sum(vec3 P, vec3 N, vec3 V) {
    vec3 c = vec3(0.0);
    vec3 R = reflect(-V, N);
    bool spec = area_spec();
    float s = g_shininess;
#if CULLED
    ivec4 lists = piece_area_lists(P);
    int first = lists.x;
    ivec4 n = ivec4(lists.y & 0xFFFF, lists.y >> 16, lists.z & 0xFFFF, lists.z >> 16);
#else
    ivec4 n = u_area_counts;
#endif
    int i = 0;
#if (AREA_KINDS & 1) != 0
    for (int k = 0; k < n.x; ++k) {
        AreaLight l = AREA_AT(i++);
        c += area_colour(l, rect_terms(l, P, N, R, s, spec));
    }
#else
    i += n.x;
#endif
#if (AREA_KINDS & 2) != 0
    for (int k = 0; k < n.y; ++k) {
        AreaLight l = AREA_AT(i++);
        c += area_colour(l, disk_terms(l, P, N, R, s, spec));
    }
#else
    i += n.y;
#endif
#if (AREA_KINDS & 4) != 0
    for (int k = 0; k < n.z; ++k) {
        AreaLight l = AREA_AT(i++);
        c += l.color.w > 0.5 ? shaped_sphere(l, P, N, R, s, spec) : area_colour(l, sphere_terms(l, P, N, R, s, spec));
    }
#else
    i += n.z;
#endif
#if (AREA_KINDS & 8) != 0
    for (int k = 0; k < n.w; ++k) {
        AreaLight l = AREA_AT(i++);
        c += area_colour(l, tube_terms(l, P, N, R, s, spec));
    }
#endif
    return c;
}
