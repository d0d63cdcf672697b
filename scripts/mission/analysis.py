"""Tracking figures of a mission run, per phase."""

from __future__ import annotations

import numpy as np

ALT, ALT_T = "PointMass.altitude", "Autopilot.altitudeTarget"
TAS, TAS_T = "PointMass.trueAirspeed", "Autopilot.airspeedTarget"


def settling_time(t, err, band, t_from):
    """First time after which |err| stays within band (relative to t_from); nan if never."""
    outside = np.nonzero(np.abs(err) > band)[0]
    if len(outside) == 0:
        return 0.0
    k = outside[-1] + 1
    return float(t[k] - t_from) if k < len(t) else float("nan")


def lag(t, y, y_target, max_lag=60.0):
    """Time shift tau >= 0 minimising RMS(y(t) - y_target(t - tau)) [s] (1 s resolution, then 0.1 s)."""
    dt = t[1] - t[0]
    best = (np.inf, 0.0)
    for res in (1.0, 0.1):
        lo, hi = (0.0, max_lag) if res == 1.0 else (max(0.0, best[1] - 1.0), best[1] + 1.0)
        for tau in np.arange(lo, hi + 1e-9, res):
            s = int(round(tau / dt))
            e = y[s:] - y_target[: len(y_target) - s] if s else y - y_target
            r = float(np.sqrt(np.mean(e * e)))
            if r < best[0]:
                best = (r, tau)
    return best[1]


def phase_figures(res, mission, alt_band=30.0, tas_band=1.0, settle_margin=0.0):
    """Per phase: overshoots, settling times, steady errors after the transients."""
    t = res.time
    h, ht, v, vt = res[ALT], res[ALT_T], res[TAS], res[TAS_T]
    rows = []
    for p in mission.phases:
        inph = (t >= p.t0) & (t < p.t1)
        if not inph.any():
            continue
        eh, ev = h[inph] - ht[inph], v[inph] - vt[inph]
        tp = t[inph]
        after = tp >= p.t_settled
        st_h = settling_time(tp[after], eh[after], alt_band, p.t_settled) if after.any() else np.nan
        st_v = settling_time(tp[after], ev[after], tas_band, p.t_settled) if after.any() else np.nan
        # overshoot past the final target, in the direction of the change
        dh, dv = p.h_to - p.h_from, vt[inph][-1] - vt[inph][0]
        os_h = float(np.max(np.sign(dh) * (h[inph] - p.h_to))) if abs(dh) > 1 else float(np.max(np.abs(eh)))
        os_v = float(np.max(np.sign(dv) * (v[inph] - vt[inph][-1]))) if abs(dv) > 0.5 else float(np.max(np.abs(ev)))
        rows.append({
            "phase": p.name, "kind": p.kind, "t0": p.t0, "t1": p.t1, "t_settled": p.t_settled,
            "max_alt_err": float(np.max(np.abs(eh))), "max_tas_err": float(np.max(np.abs(ev))),
            "alt_overshoot": max(os_h, 0.0), "tas_overshoot": max(os_v, 0.0),
            "alt_settling_s": st_h, "tas_settling_s": st_v,
            "tas_lag_s": lag(tp, v[inph], vt[inph]) if abs(dv) > 0.5 else 0.0,
        })
    return rows


def steady_errors(res, mission, transient_s: float):
    """Max |alt err| and |TAS err| from (end of each phase's transitions + transient_s) to its end."""
    t = res.time
    eh = np.abs(res[ALT] - res[ALT_T])
    ev = np.abs(res[TAS] - res[TAS_T])
    out = []
    for p in mission.phases:
        sel = (t >= p.t_settled + transient_s) & (t < p.t1)
        if sel.any():
            out.append((p.name, float(eh[sel].max()), float(ev[sel].max())))
    return out


def format_rows(rows) -> str:
    hdr = (f"{'phase':<20s} {'kind':<8s} {'max|dh|':>8s} {'max|dV|':>8s} {'h over':>7s} {'V over':>7s} "
           f"{'h settle':>8s} {'V settle':>8s} {'V lag':>6s}")
    lines = [hdr]
    for r in rows:
        lines.append(f"{r['phase']:<20s} {r['kind']:<8s} {r['max_alt_err']:8.1f} {r['max_tas_err']:8.2f} "
                     f"{r['alt_overshoot']:7.1f} {r['tas_overshoot']:7.2f} {r['alt_settling_s']:8.1f} "
                     f"{r['tas_settling_s']:8.1f} {r['tas_lag_s']:6.1f}")
    return "\n".join(lines) + "\n(m, m/s, s; settling: after the phase's transitions, bands 30 m / 1 m/s)"
