"""Groundwork for issue 41's area lights (the renderer's are in shaders/include/area.glsl): the
closed forms a rect light's Phong terms need, in float64 numpy, checked against quadrature over the light's
surface, and what the interpolation for a non-integer shininess leaves open. Run it:

    python docs/area_lights/closed_forms.py

For a one-sided emitter A seen from a surface point (directions u from the point), a light of
uniform radiance Le adds Le kd tau_1(N) and Le ks tau_n(R) (R = reflect(-V, N)), with

    tau_n(w) = integral over A clipped to {w.u >= 0} and {N.u >= 0} of (w.u)^n du.

Divergence theorem on the cone over A with the field (w.x)^(n-1) |x|^p w (any p) gives, for
real n >= 1 and a spherical polygon with edges i (outward side normals n_i, arcs of angle T_i):

    tau_n = ((n - 1) tau_(n-2) - sum_i (w.n_i) E_i^(n-1)) / (n + 1),
    E^k = integral_0^T (a cos t + b sin t)^k dt,  a = w.u_i, b = w.s_i (s_i: the unit tangent),
    E^k = ((k - 1) c^2 E^(k-2) - [f^(k-1) f']_0^T) / k,  c^2 = a^2 + b^2,  E^0 = T,
    E^1 = a sin T + b (1 - cos T),

so tau_1 = -1/2 sum (w.n_i) T_i (Lambert's formula) and tau_0 is the solid angle: every integer
n in closed form, O(n m) for m edges. A non-integer s between integers has none; log tau_s is
convex in s (Hoelder), so the chord through s-1/2's neighbours bounds it above and the secants
from outside bound it below: tau_s is bracketed by closed forms at floor(s)-1 .. floor(s)+2.
"""

from __future__ import annotations

import math

import numpy as np


def clip(poly: np.ndarray, normal: np.ndarray) -> np.ndarray:
    """The polygon (m, 3), relative to the shading point, clipped to {normal . x >= 0}."""
    out = []
    m = len(poly)
    for i in range(m):
        p, q = poly[i], poly[(i + 1) % m]
        dp, dq = float(p @ normal), float(q @ normal)
        if dp >= 0:
            out.append(p)
        if (dp >= 0) != (dq >= 0):
            out.append(p + (q - p) * (dp / (dp - dq)))
    return np.array(out).reshape(-1, 3)


def _edges(poly: np.ndarray):
    u = poly / np.linalg.norm(poly, axis=1, keepdims=True)
    v = np.roll(u, -1, axis=0)
    cross = np.cross(u, v)
    sin_t = np.linalg.norm(cross, axis=1)
    cos_t = np.einsum("ij,ij->i", u, v)
    theta = np.arctan2(sin_t, cos_t)                            # not acos: exact near 0
    side = cross / np.maximum(sin_t, 1e-300)[:, None]
    inside = u.sum(axis=0)                                      # a convex polygon's interior
    side = np.where((side @ inside)[:, None] > 0, -side, side)  # outward side normals
    tangent = v - cos_t[:, None] * u
    tangent /= np.maximum(np.linalg.norm(tangent, axis=1), 1e-300)[:, None]
    return u, theta, side, tangent


def solid_angle(poly: np.ndarray) -> float:
    """Van Oosterom and Strackee over a fan of triangles (a convex polygon)."""
    u = poly / np.linalg.norm(poly, axis=1, keepdims=True)
    total = 0.0
    for k in range(1, len(u) - 1):
        a, b, c = u[0], u[k], u[k + 1]
        total += 2.0 * math.atan2(abs(float(a @ np.cross(b, c))), 1.0 + a @ b + b @ c + c @ a)
    return total


def moment(poly: np.ndarray, w: np.ndarray, n: int) -> float:
    """tau_n(w) over the polygon (already clipped to w.u >= 0), integer n >= 0."""
    if len(poly) < 3:
        return 0.0
    u, theta, side, tangent = _edges(poly)
    a = u @ w
    b = tangent @ w
    c2 = a * a + b * b
    wn = side @ w
    f0, d0 = a, b                                               # f and f' at t = 0
    fT = a * np.cos(theta) + b * np.sin(theta)
    dT = -a * np.sin(theta) + b * np.cos(theta)
    if n % 2 == 0:
        tau, k_edge, E = solid_angle(poly), 1, a * np.sin(theta) + b * (1 - np.cos(theta))   # tau_0, E^1
        k_tau = 0
    else:
        tau, k_edge, E = -0.5 * float(wn @ theta), 0, theta.copy()                          # tau_1, E^0
        k_tau = 1
    E_prev = None
    while k_tau < n:
        # E^(k_tau + 1) from E^(k_tau - 1): k_edge climbs by 2 alongside
        k_next = k_tau + 1
        if k_next != k_edge:
            E_prev, E = E, ((k_next - 1) * c2 * E - (fT ** (k_next - 1) * dT - f0 ** (k_next - 1) * d0)) / k_next
            k_edge = k_next
        n_next = k_tau + 2
        tau = ((n_next - 1) * tau - float(wn @ E)) / (n_next + 1)
        k_tau = n_next
        E_prev, E = E, ((k_edge + 1) * c2 * E - (fT ** (k_edge + 1) * dT - f0 ** (k_edge + 1) * d0)) / (k_edge + 2)
        k_edge += 2
    return tau


def quadrature(corners: np.ndarray, P: np.ndarray, N: np.ndarray, w: np.ndarray, s: float, k: int | None = None) -> float:
    """The same integral over the emitter's surface, by another route: the rectangle itself
    clipped in 3D by the planes through P (so the integrand is smooth on what is left), cut
    into a fan of triangles, each integrated by collapsed Gauss-Legendre (Duffy, k x k points) of
    (w.u)^s cos_l / d^2 dA, the emitter facing away from its corners' winding normal; k grows as
    the lobe narrows (its width goes as 1 / sqrt(s))."""
    k = max(48, int(14 * math.sqrt(s))) if k is None else k
    light_n = np.cross(corners[1] - corners[0], corners[3] - corners[0])
    light_n /= np.linalg.norm(light_n)
    poly = clip(clip(corners - P, N), w)
    if len(poly) < 3:
        return 0.0
    x, wt = np.polynomial.legendre.leggauss(k)
    x, wt = 0.5 * (x + 1), 0.5 * wt
    total = 0.0
    for j in range(1, len(poly) - 1):
        A, B, C = poly[0], poly[j], poly[j + 1]
        # Duffy: (a, b) in the square -> A + a (B - A) + a b (C - B), Jacobian a |(B-A) x (C-B)|
        X = A + x[:, None, None] * (B - A) + (x[:, None] * x[None, :])[..., None] * (C - B)
        jac = x[:, None] * np.linalg.norm(np.cross(B - A, C - B))
        dist = np.linalg.norm(X, axis=2)
        u = X / dist[..., None]
        cos_l = np.clip(-(u @ light_n), 0.0, None)
        f = np.clip(u @ w, 0.0, None) ** s * cos_l / dist ** 2
        total += float((wt[:, None] * wt[None, :] * jac * f).sum())
    return total


def bracket(poly: np.ndarray, w: np.ndarray, s: float) -> tuple[float, float, float]:
    """(lower, estimate, upper) of tau_s for a non-integer s >= 1 from closed forms at the
    four integers around it: log-convexity's chord above, its secants below."""
    a = math.floor(s)
    lam = s - a
    logs = {k: math.log(max(moment(poly, w, k), 1e-300)) for k in (a - 1, a, a + 1, a + 2)}
    upper = (1 - lam) * logs[a] + lam * logs[a + 1]
    lower = max(logs[a] + lam * (logs[a] - logs[a - 1]), logs[a + 1] + (lam - 1) * (logs[a + 2] - logs[a + 1]))
    return math.exp(lower), math.exp(0.5 * (lower + upper)), math.exp(upper)


def moment_zonal(poly: np.ndarray, w: np.ndarray, s: float, nodes: int = 64) -> float:
    """tau_s for any real s >= 0 by the zonal edge formula: for a lobe g(w.u) with
    G(t) = integral_(-1)^t g, the divergence theorem with the field G(t) / (1 - t^2) grad t gives
    tau = sum_i (w.n_i) integral over edge i of G(t) / (1 - t^2) dtheta, plus 2 pi G(1) where the
    polygon holds w; for g = max(t, 0)^s, G = t^(s+1) / (s + 1). One smooth 1D integral per edge
    (here Gauss-Legendre with ``nodes`` points): a route for a non-integer shininess whose error
    bound is still to be proven (the integrand peaks as an edge passes near w)."""
    if len(poly) < 3:
        return 0.0
    u, theta, side, tangent = _edges(poly)
    x, wt = np.polynomial.legendre.leggauss(nodes)
    total = 0.0
    for i in range(len(u)):
        t = 0.5 * theta[i] * (x + 1)
        c = np.clip(np.cos(t) * (u[i] @ w) + np.sin(t) * (tangent[i] @ w), 0.0, 1.0)
        total += float(side[i] @ w) * 0.5 * theta[i] * float(wt @ (c ** (s + 1) / (1 - c * c)))
    if np.all(side @ w < 0) and u.sum(axis=0) @ w > 0:
        total += 2 * math.pi
    return total / (s + 1)


def main() -> None:
    rng = np.random.default_rng(41)
    worst_int = 0.0
    gaps = {}
    zonal: list[float] = []
    cases = 0
    for trial in range(40):
        centre = rng.normal(size=3) * [2, 1, 2] + [0, 1.2, 0]
        centre[1] = rng.uniform(-0.5, 2.0)                     # some straddle the horizon
        size = rng.uniform(0.05, 3.0, size=2)
        frame = np.linalg.qr(rng.normal(size=(3, 3)))[0]
        corners = centre + np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]]) * [size[0], size[1], 0] @ frame.T
        if np.cross(corners[1] - corners[0], corners[3] - corners[0]) @ (centre - 0) > 0:
            corners = corners[::-1]                            # the emitting side faces the point
        P, N = np.zeros(3), np.array([0.0, 1.0, 0.0])
        V = rng.normal(size=3)
        V[1] = abs(V[1]) + 0.1
        V /= np.linalg.norm(V)
        R = 2 * (N @ V) * N - V
        for w, ns in ((N, (1,)), (R, (1, 2, 7, 64, 300))):
            poly = clip(clip(corners, N), w)
            for n in ns:
                exact = moment(poly, w, n)
                ref = quadrature(corners, P, N, w, n)
                scale = max(abs(ref), 1e-12)
                worst_int = max(worst_int, abs(exact - ref) / scale if ref > 1e-9 else abs(exact - ref))
                cases += 1
        poly = clip(clip(corners, N), R)
        for s in (1.5, 7.5, 64.5, 300.5):
            lo, est, hi = bracket(poly, R, s)
            ref = quadrature(corners, P, N, R, s)
            if s < 10 and ref > 1e-9:
                zonal.append(abs(moment_zonal(poly, R, s) - ref) / ref)
            if ref > 1e-9:
                assert lo <= ref * (1 + 1e-6) and ref <= hi * (1 + 1e-6), (s, lo, ref, hi)
                gaps.setdefault(s, []).append((hi - lo) / ref)
    print(f"integer exponents (1, 2, 7, 64, 300; {cases} cases, horizons included): worst relative "
          f"difference from quadrature {worst_int:.2e}")
    print(f"zonal edge formula, shininess 1.5 and 7.5 (64 nodes an edge): worst relative difference "
          f"from quadrature {max(zonal):.2e}")
    for s, g in gaps.items():
        print(f"shininess {s:g}: bracket width relative to the value: median {np.median(g):.2e}, max {max(g):.2e}")


if __name__ == "__main__":
    main()
