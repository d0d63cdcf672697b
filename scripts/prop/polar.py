"""Section polars: NeuralFoil (through AeroSandbox's KulfanAirfoil wrapper, which
blends NeuralFoil with a 360-degree post-stall model beyond about +-20 deg and
adds its compressibility correction), tabulated once on a grid of angle of
attack x log10(Re) x Mach and then interpolated (trilinear) by the BEM.

Reynolds numbers are clipped to [RE_MIN, RE_MAX] and Mach numbers to
[0, MACH_MAX]: below 1e4 the tiny loads do not matter and NeuralFoil is far
outside its useful range; the top of the grid (tip Mach ~0.6 at 200 rad/s)
stays inside.

The raw tables are smoothed with a Gaussian kernel, SMOOTH_ALPHA_DEG in angle
of attack (periodic) and SMOOTH_LOG_RE decades in log10(Re): at the low
Reynolds numbers of this propeller (3e4..1e5 at 15 km) NeuralFoil predicts
abrupt, Re-sensitive laminar-bubble stall, which on a 40-element blade turns
into a staircase of section-by-section stall in thrust and torque. Stall on a
rotating blade is gradual (3-D rotational augmentation, free-stream turbulence),
so the smoothed polar is the better physical model and makes the table C1-
interpolable without wiggles. cl_max drops by a few hundredths; attached-flow
lift slope and drag are unchanged to ~1 %.
"""

import numpy as np

RE_MIN, RE_MAX = 1.0e4, 4.0e6
MACH_MAX = 0.7
ALPHA = np.linspace(-180.0, 180.0, 1441)  # 0.25 deg
LOG_RE = np.linspace(np.log10(RE_MIN), np.log10(RE_MAX), 27)
MACH = np.linspace(0.0, MACH_MAX, 8)
MODEL_SIZE = "large"
SMOOTH_ALPHA_DEG = 1.5
SMOOTH_LOG_RE = 0.1


def _gauss_smooth(t, axis, sigma_steps, periodic):
    n = int(np.ceil(4 * sigma_steps))
    w = np.exp(-0.5 * (np.arange(-n, n + 1) / sigma_steps) ** 2)
    w /= w.sum()
    t = np.moveaxis(t, axis, 0)
    if periodic:  # first and last rows are the same angle
        core = t[:-1]
        pad = np.concatenate([core[-n:], core, core[:n]])
    else:
        pad = np.concatenate([np.repeat(t[:1], n, 0), t, np.repeat(t[-1:], n, 0)])
    out = sum(wk * pad[k:k + (len(pad) - 2 * n)] for k, wk in enumerate(w))
    if periodic:
        out = np.concatenate([out, out[:1]])
    return np.moveaxis(out, 0, axis)


class PolarTable:
    def __init__(self, airfoil_name):
        import aerosandbox as asb

        self.name = airfoil_name
        kulfan = asb.Airfoil(airfoil_name).to_kulfan_airfoil()
        a, lr, m = np.meshgrid(ALPHA, LOG_RE, MACH, indexing="ij")
        out = kulfan.get_aero_from_neuralfoil(
            alpha=a.ravel(), Re=10.0 ** lr.ravel(), mach=m.ravel(),
            model_size=MODEL_SIZE, include_360_deg_effects=True)
        shape = a.shape
        self.cl = np.asarray(out["CL"]).reshape(shape)
        self.cd = np.asarray(out["CD"]).reshape(shape)
        # exact periodicity in alpha (the two ends are the same angle)
        for t in (self.cl, self.cd):
            t[0] = t[-1] = 0.5 * (t[0] + t[-1])
        self.cl_raw, self.cd_raw = self.cl.copy(), self.cd.copy()
        sa = SMOOTH_ALPHA_DEG / (ALPHA[1] - ALPHA[0])
        sr = SMOOTH_LOG_RE / (LOG_RE[1] - LOG_RE[0])
        self.cl = _gauss_smooth(_gauss_smooth(self.cl, 0, sa, True), 1, sr, False)
        # drag smoothed in log space (stays positive)
        self.cd = np.exp(_gauss_smooth(_gauss_smooth(np.log(self.cd), 0, sa, True), 1, sr, False))

    def __call__(self, alpha_deg, re, mach):
        """cl, cd at alpha [deg] (any value, periodic), Re, Mach (clipped)."""
        al = np.mod(alpha_deg + 180.0, 360.0) - 180.0
        fa = (al - ALPHA[0]) / (ALPHA[1] - ALPHA[0])
        fr = (np.log10(np.clip(re, RE_MIN, RE_MAX)) - LOG_RE[0]) / (LOG_RE[1] - LOG_RE[0])
        fm = np.clip(mach, 0.0, MACH_MAX) / (MACH[1] - MACH[0])
        ia = np.clip(np.floor(fa).astype(int), 0, len(ALPHA) - 2)
        ir = np.clip(np.floor(fr).astype(int), 0, len(LOG_RE) - 2)
        im = np.clip(np.floor(fm).astype(int), 0, len(MACH) - 2)
        ta, tr, tm = fa - ia, fr - ir, fm - im
        res = []
        for tab in (self.cl, self.cd):
            v = 0.0
            for da, wa in ((0, 1 - ta), (1, ta)):
                for dr, wr in ((0, 1 - tr), (1, tr)):
                    for dm, wm in ((0, 1 - tm), (1, tm)):
                        v = v + wa * wr * wm * tab[ia + da, ir + dr, im + dm]
            res.append(v)
        return res[0], res[1]
