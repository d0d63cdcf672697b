"""Blade-element-momentum solver for a propeller (vectorised numpy).

Per blade section (radius r, chord c, pitch beta from the plane of rotation),
with axial and tangential inflow U_a = V + u, U_t = Omega r - v and inflow angle
phi = atan2(U_a, U_t), annulus momentum with Prandtl tip and hub loss F gives

    W (sin(phi)^2 - s cn) = V sin(phi)            (axial,     s = sigma'/(4F))
    W (sin(phi)cos(phi) + s ct) = Omega r sin(phi)  (tangential)

with sigma' = B c/(2 pi r), cn = cl cos(phi) - cd sin(phi), ct = cl sin(phi) +
cd cos(phi), alpha = beta - phi. Eliminating W gives Ning's (2014) single
equation in phi, written without divisions so that it also holds in hover
(V = 0) and for the stopped propeller (Omega = 0):

    R(phi) = Omega r (sin(phi)^2 - s cn) - V (sin(phi)cos(phi) + s ct) = 0.

R < 0 at phi -> 0 and R > 0 at phi = 90 deg for every section and operating
point of the grid (V, Omega >= 0, not both 0), so the root is bracketed in
(0, 90 deg]: the bracket is the first sign change of R on a 0.5 deg scan, then
bisection to machine precision. In the windmill (turbine) state with local
turbine induction a_t = -u/V > 0.4, momentum theory is replaced by Buhl's
(2005) C1-continuous empirical thrust relation (the term sin^2 - s cn then
becomes sin(phi)^2/(1 - a_t)). Section Reynolds and Mach numbers use the
un-induced speed sqrt(V^2 + (Omega r)^2) (as CCBlade does), so R depends on
phi only. V = Omega = 0 gives T = Q = 0 exactly.
"""

import numpy as np

N_SCAN = 181  # phi samples on (0, 90 deg]
N_BISECT = 52


def _axial_term(sphi, s, cn, F):
    """sin(phi)^2 * (1 - k) in the momentum region, Buhl's relation beyond."""
    mom = sphi**2 - s * cn
    kt = -s * cn / np.maximum(sphi**2, 1e-300)  # turbine-convention k
    buhl_region = kt > 2.0 / 3.0
    if not np.any(buhl_region):
        return mom
    g1 = 2.0 * F * kt - (10.0 / 9.0 - F)
    g2 = np.maximum(2.0 * F * kt - (4.0 / 3.0 - F) * F, 1e-300)
    g3 = 2.0 * F * kt - (25.0 / 9.0 - 2.0 * F)
    small = np.abs(g3) < 1e-6
    at = np.where(small, 1.0 - 1.0 / (2.0 * np.sqrt(g2)),
                  (g1 - np.sqrt(g2)) / np.where(small, 1.0, g3))
    return np.where(buhl_region, sphi**2 / (1.0 - at), mom)


class Rotor:
    def __init__(self, blades, tip_radius, hub_radius, r, chord, twist_deg, dr, polar):
        self.B, self.R, self.Rh = blades, tip_radius, hub_radius
        self.r, self.c, self.beta, self.dr = map(np.asarray, (r, chord, twist_deg, dr))
        self.polar = polar
        self.sigma = blades * self.c / (2.0 * np.pi * self.r)

    def _section(self, phi, omega_r, V, re, mach):
        """Residual and the terms needed for the loads at inflow angle phi."""
        sphi, cphi = np.sin(phi), np.cos(phi)
        asp = np.maximum(np.abs(sphi), 1e-12)
        ftip = 2 / np.pi * np.arccos(np.exp(-self.B * (self.R - self.r) / (2 * self.r * asp)))
        fhub = 2 / np.pi * np.arccos(np.exp(-self.B * (self.r - self.Rh) / (2 * self.Rh * asp)))
        F = np.maximum(ftip * fhub, 1e-8)
        cl, cd = self.polar(self.beta - np.degrees(phi), re, mach)
        cn = cl * cphi - cd * sphi
        ct = cl * sphi + cd * cphi
        s = self.sigma / (4.0 * F)
        ax = _axial_term(sphi, s, cn, F)
        tg = sphi * cphi + s * ct
        return omega_r * ax - V * tg, ax, tg, cn, ct

    def solve(self, omega, V, rho, mu, a_sound):
        """Thrust T [N] and shaft torque Q [N m] at arrays omega, V, rho, mu, a."""
        om = np.asarray(omega, float)[:, None]
        V = np.asarray(V, float)[:, None]
        rho = np.asarray(rho, float)[:, None]
        omega_r = om * self.r[None, :]
        w0 = np.hypot(V, omega_r)
        re = rho * w0 * self.c / np.asarray(mu, float)[:, None]
        mach = w0 / np.asarray(a_sound, float)[:, None]
        P, N = omega_r.shape
        # scan (0, pi/2] for the first sign change from - to +
        grid = np.linspace(0.0, np.pi / 2, N_SCAN)
        grid[0] = 1e-6
        res = np.stack([self._section(p, omega_r, V, re, mach)[0] for p in grid], axis=-1)
        neg, pos = res[..., :-1] < 0, res[..., 1:] >= 0
        change = neg & pos
        nroots = change.sum(axis=-1)
        j = np.argmax(change, axis=-1)
        lo, hi = grid[j], grid[j + 1]
        still = (V == 0) & (om == 0)
        bad = (nroots == 0) & ~np.broadcast_to(still, nroots.shape)
        if np.any(bad):
            raise RuntimeError(f"{bad.sum()} sections without a bracketed root")
        for _ in range(N_BISECT):
            mid = 0.5 * (lo + hi)
            rm = self._section(mid, omega_r, V, re, mach)[0]
            lo, hi = np.where(rm < 0, mid, lo), np.where(rm < 0, hi, mid)
        phi = 0.5 * (lo + hi)
        _, ax, tg, cn, ct = self._section(phi, omega_r, V, re, mach)
        sphi = np.sin(phi)
        # W from both momentum equations (least squares: well conditioned for
        # Omega = 0 as for V = 0): W ax = V sin(phi), W tg = Omega r sin(phi)
        W = sphi * (V * ax + omega_r * tg) / (ax**2 + tg**2)
        W = np.where(np.broadcast_to(still, W.shape), 0.0, W)
        q = 0.5 * rho * W**2 * self.B * self.c * self.dr
        T = np.sum(q * cn, axis=-1)
        Q = np.sum(q * ct * self.r, axis=-1)
        return T, Q, {"phi": phi, "nroots": nroots, "W": W, "re": re, "mach": mach,
                      "alpha": self.beta - np.degrees(phi)}
