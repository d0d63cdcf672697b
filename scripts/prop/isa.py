"""ISA atmosphere vs geometric altitude (constants of shared/reference/isa.md).

Layers up to 32 km geopotential; viscosity by Sutherland's law.
"""

import numpy as np

G0 = 9.80665  # m/s^2 (ISA only)
R_AIR = 287.05287  # J/(kg K)
KAPPA = 1.4
R_EARTH = 6356766.0  # m, geometric -> geopotential
T0, P0 = 288.15, 101325.0
H11, T11, P11 = 11000.0, 216.65, 22632.040
H20 = 20000.0
BETA_TROPO, BETA_20 = -0.0065, 0.001
P20 = P11 * np.exp(-(H20 - H11) * G0 / (R_AIR * T11))  # 5474.87 Pa, continuous at 20 km


def atmosphere(h):
    """(rho [kg/m^3], T [K], a [m/s], mu [Pa s]) at geometric altitude h [m] (0..32 km)."""
    h = np.asarray(h, dtype=float)
    H = R_EARTH * h / (R_EARTH + h)
    T = np.where(H <= H11, T0 + BETA_TROPO * H,
                 np.where(H <= H20, T11, T11 + BETA_20 * (H - H20)))
    p_tropo = P0 * (np.minimum(T0 + BETA_TROPO * H, T0) / T0) ** (-G0 / (R_AIR * BETA_TROPO))
    p_iso = P11 * np.exp(-(H - H11) * G0 / (R_AIR * T11))
    p_20 = P20 * ((T11 + BETA_20 * (H - H20)) / T11) ** (-G0 / (R_AIR * BETA_20))
    p = np.where(H <= H11, p_tropo, np.where(H <= H20, p_iso, p_20))
    rho = p / (R_AIR * T)
    a = np.sqrt(KAPPA * R_AIR * T)
    mu = 1.458e-6 * T**1.5 / (T + 110.4)
    return rho, T, a, mu
