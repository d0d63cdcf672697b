"""Smooth ISA and isentropic air data, the Python twin of
``models/environment/src/isa.rs`` and ``air_data.rs``.

Used by the mission script to turn calibrated airspeeds (KCAS) and Mach
numbers into the true airspeed the Autopilot's ``airspeedTarget`` expects.
The PointMass FMU computes its ``calibratedAirspeed`` output with the same
formulas, so a target of 170 KCAS is met when the FMU shows 170 KCAS.

All functions take floats or numpy arrays.

Constants: ``/work/shared/reference/isa.md``. Smooth ISA: DESIGN.md section 5
(w = 100 m); below 7 km geopotential it is the exact troposphere law to
rounding.
"""

from __future__ import annotations

import math

import numpy as np

G0 = 9.80665
R = 287.05287
KAPPA = 1.4
T0 = 288.15
P0 = 101325.0
RHO0 = 1.225
EARTH_RADIUS = 6356766.0
A0 = math.sqrt(KAPPA * R * T0)  # 340.294 m/s
BETA1, BETA2, BETA3 = -0.0065, 0.0, 0.001
T11 = 216.65
EXP_TRO = -G0 / (R * BETA1)  # 5.25588
EXP_STR = -G0 / (R * BETA3)  # -34.1632
SCALE_H11 = R * T11 / G0  # 6341.616 m
P11 = P0 * (T11 / T0) ** EXP_TRO
P20 = P11 * math.exp(-9000.0 / SCALE_H11)

FT = 0.3048
KT = 1852.0 / 3600.0
NM = 1852.0
FPM = FT / 60.0


def geopotential(h: float) -> float:
    """H = r*h/(r + h) [m] of the geometric altitude h [m]."""
    return EARTH_RADIUS * h / (EARTH_RADIUS + h)


def geometric(H: float) -> float:
    """h = r*H/(r - H) [m] of the geopotential altitude H [m]."""
    return EARTH_RADIUS * H / (EARTH_RADIUS - H)


def _softplus(x, w):
    return np.maximum(x, 0.0) + w * np.log1p(np.exp(-np.abs(x) / w))


def _sigmoid(x, w):
    # 1/(1 + e^-z) written so that neither branch overflows
    z = np.asarray(x, dtype=float) / w
    e = np.exp(-np.abs(z))
    return np.where(z >= 0, 1.0 / (1.0 + e), e / (1.0 + e))


def temperature_pressure(h_geometric, width: float = 100.0):
    """Smooth-ISA static temperature [K] and pressure [Pa] at geometric altitude [m]."""
    H = geopotential(h_geometric)
    w = width
    t = (T0 + BETA1 * H + (BETA2 - BETA1) * _softplus(H - 11000.0, w)
         + (BETA3 - BETA2) * _softplus(H - 20000.0, w))
    s1, s2 = _sigmoid(H - 11000.0, w), _sigmoid(H - 20000.0, w)
    ln_iso = math.log(P11) - (H - 11000.0) / SCALE_H11
    # the troposphere law is defined below 44 km and the 20-32 km law above
    # -196 km: both are finite over the whole flight envelope
    ln_tro = math.log(P0) + EXP_TRO * np.log1p(BETA1 / T0 * H)
    ln_str = math.log(P20) + EXP_STR * np.log1p(BETA3 / T11 * (H - 20000.0))
    ln_p = (1.0 - s1) * ln_tro + (s1 - s2) * ln_iso + s2 * ln_str
    return t, np.exp(ln_p)


def density(h_geometric: float) -> float:
    t, p = temperature_pressure(h_geometric)
    return p / (R * t)


def speed_of_sound(h_geometric: float) -> float:
    t, _ = temperature_pressure(h_geometric)
    return np.sqrt(KAPPA * R * t)


def _impact_pressure(p: float, mach: float) -> float:
    return p * np.expm1(3.5 * np.log1p(0.2 * mach * mach))


def _mach_from_impact(qc: float, p: float) -> float:
    return np.sqrt(np.expm1(2.0 / 7.0 * np.log1p(qc / p)) / 0.2)


def tas_from_cas(cas: float, h_geometric: float):
    """True airspeed [m/s] that shows calibrated airspeed ``cas`` [m/s] at altitude [m]."""
    t, p = temperature_pressure(h_geometric)
    qc = _impact_pressure(P0, cas / A0)
    return _mach_from_impact(qc, p) * np.sqrt(KAPPA * R * t)


def cas_from_tas(tas: float, h_geometric: float) -> float:
    """Calibrated airspeed [m/s] of true airspeed ``tas`` [m/s] at altitude [m]."""
    t, p = temperature_pressure(h_geometric)
    qc = _impact_pressure(p, tas / np.sqrt(KAPPA * R * t))
    return A0 * _mach_from_impact(qc, P0)


def tas_from_mach(mach: float, h_geometric: float) -> float:
    return mach * speed_of_sound(h_geometric)


def flight_level_to_geometric(fl: float) -> float:
    """Geometric altitude [m] of flight level ``fl`` (pressure altitude fl*100 ft,
    which is geopotential altitude in the standard atmosphere)."""
    return geometric(fl * 100.0 * FT)
