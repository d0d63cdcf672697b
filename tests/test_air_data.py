"""Air data at t = 0 against /work/shared/reference/isa.md (values computed
with the Python package `ambiance`, independent of our code).

Tolerances are those isa.md states for the smooth ISA of DESIGN.md §5:
≤ 2e-6 relative away from the knees; within a few hundred metres of 11 km and
20 km ΔT ≤ 0.46 K and |Δp/p| ≤ 2e-5. The table's pressures above 11 km use
ambiance's rounded base p11 = 22632.0 Pa instead of 22632.040 Pa (isa.md's
layer table), so they are 0.040/22632 = 1.77e-6 low: allowed for there.
"""

import math

import pytest

from conftest import geometric_from_geopotential, rel

R_AIR = 287.05287  # isa.md
KAPPA = 1.4        # isa.md
SMOOTH_REL = 2e-6              # isa.md: away from the knees
KNEE_DT, KNEE_DP = 0.46, 2e-5  # isa.md: near 11 km and 20 km
AMBIANCE_P11_LOW = 0.040 / 22632.040  # 1.77e-6

# isa.md, "Exact ISA at geometric altitude h": h, T [K], p [Pa], ρ [kg/m³], a [m/s]
GEOMETRIC_TABLE = [
    (0.0, 288.1500, 101325.000, 1.225000, 340.2940),
    (1000.0, 281.6510, 89876.278, 1.111660, 336.4346),
    (5000.0, 255.6755, 54048.262, 0.736429, 320.5454),
    (8000.0, 236.2154, 35651.602, 0.525786, 308.1052),
    (11000.0, 216.7735, 22699.937, 0.364801, 295.1536),  # H = 10981 m: 19 m below the knee
    (15000.0, 216.6500, 12111.786, 0.194755, 295.0695),
    (20000.0, 216.6500, 5529.291, 0.088910, 295.0695),   # H = 19937 m: 63 m below the knee
]
NEAR_KNEE = {11000.0, 20000.0}


def _air_data_at_start(make_slave, params):
    s = make_slave()
    s.setup()
    s.enter_init(params)
    s.exit_init()
    names = ["staticTemperature", "staticPressure", "density", "speedOfSound", "altitude",
             "mach", "totalPressure", "totalTemperature", "trueAirspeed", "dynamicPressure"]
    return dict(zip(names, s.get(names)))


def _table_digits(x):
    """Half a unit in the last printed digit of the table value (its rounding)."""
    s = repr(x)
    return 0.5 * 10.0 ** -(len(s.split(".")[1]) if "." in s else 0)


@pytest.mark.parametrize("h,T,p,rho,a", GEOMETRIC_TABLE, ids=[f"h={int(r[0])}m" for r in GEOMETRIC_TABLE])
def test_isa_at_geometric_altitude(make_slave, h, T, p, rho, a):
    y = _air_data_at_start(make_slave, {"altitude0": h})
    assert y["altitude"] == h, f"altitude output {y['altitude']} != altitude0 {h}"
    # table values are rounded: 4 decimals for T/a, 3 for p, 6 for ρ
    r_T, r_p, r_rho, r_a = (_table_digits(x) for x in (T, p, rho, a))
    p_extra = AMBIANCE_P11_LOW * p if h > 11000.0 else 0.0
    if h in NEAR_KNEE:
        dT_tol = KNEE_DT
        dp_tol = KNEE_DP * p + p_extra
        # ρ = p/(R T), a = √(κ R T): propagate the temperature and pressure bounds
        drho_tol = (KNEE_DP + KNEE_DT / T) * rho + p_extra * rho / p
        da_tol = 0.5 * KNEE_DT / T * a
    else:
        dT_tol = SMOOTH_REL * T
        dp_tol = SMOOTH_REL * p + p_extra
        drho_tol = SMOOTH_REL * rho + p_extra * rho / p
        da_tol = SMOOTH_REL * a
    checks = [
        ("staticTemperature", T, dT_tol + r_T),
        ("staticPressure", p, dp_tol + r_p),
        ("density", rho, drho_tol + r_rho),
        ("speedOfSound", a, da_tol + r_a),
    ]
    bad = [f"{n}: {y[n]!r} vs isa.md {ref} (|Δ| = {abs(y[n] - ref):.3g} > {tol:.3g})"
           for n, ref, tol in checks if not abs(y[n] - ref) <= tol]
    assert not bad, f"h = {h} m:\n" + "\n".join(bad)
    # consistency of the gas law and the speed of sound with isa.md's constants
    assert rel(y["density"], y["staticPressure"] / (R_AIR * y["staticTemperature"])) < 1e-12, y
    assert rel(y["speedOfSound"], math.sqrt(KAPPA * R_AIR * y["staticTemperature"])) < 1e-12, y


# isa.md "Air data (isentropic, subsonic), geopotential H": H, V, M, p, p_t, T_t.
# mass0 is lowered where 21 t could not be trimmed at that V (initialisation
# trims; CL would exceed CLmax); it does not change air data.
AIR_DATA_ROWS = [
    (7000.0, 140.0, 0.44832, 41060.72, 47133.98, 252.4043, 21000.0),
    (0.0, 60.0, None, 101325.00, 103547.19, 289.9416, 15000.0),
    (18000.0, 12.0, None, 7504.818, 7513.510, None, 30.0),
]


@pytest.mark.parametrize("H,V,M,p,pt,Tt,mass", AIR_DATA_ROWS, ids=[f"H={int(r[0])}m" for r in AIR_DATA_ROWS])
def test_air_data_row(make_slave, H, V, M, p, pt, Tt, mass):
    h = geometric_from_geopotential(H)
    y = _air_data_at_start(make_slave, {"altitude0": h, "airspeed0": V, "mass0": mass})
    assert y["trueAirspeed"] == V, y["trueAirspeed"]
    p_extra = AMBIANCE_P11_LOW if H > 11000.0 else 0.0
    checks = [("staticPressure", p, (SMOOTH_REL + p_extra) * p + _table_digits(p)),
              ("totalPressure", pt, (SMOOTH_REL + p_extra) * pt + _table_digits(pt))]
    if M is not None:
        checks.append(("mach", M, SMOOTH_REL * M + _table_digits(M)))
    if Tt is not None:
        checks.append(("totalTemperature", Tt, SMOOTH_REL * Tt + _table_digits(Tt)))
    bad = [f"{n}: {y[n]!r} vs isa.md {ref} (|Δ| = {abs(y[n] - ref):.3g} > {tol:.3g})"
           for n, ref, tol in checks if not abs(y[n] - ref) <= tol]
    assert not bad, f"H = {H} m, V = {V} m/s:\n" + "\n".join(bad)
    # isentropic relations of isa.md, exactly
    m = y["mach"]
    assert rel(m, V / y["speedOfSound"]) < 1e-12, (m, V, y["speedOfSound"])
    assert rel(y["totalTemperature"], y["staticTemperature"] * (1 + 0.2 * m * m)) < 1e-12, y
    assert rel(y["totalPressure"], y["staticPressure"] * (1 + 0.2 * m * m) ** 3.5) < 1e-12, y
    assert rel(y["dynamicPressure"], 0.5 * y["density"] * V * V) < 1e-12, y


def test_uera_density_at_7000_m(make_slave):
    # uera.md: ρ = 0.58950 kg/m³ at H = 7000 m (smooth ISA), 5 digits.
    y = _air_data_at_start(make_slave, {})
    assert abs(y["density"] - 0.58950) <= 5e-6 + SMOOTH_REL * 0.5895, y["density"]
    assert abs(y["dynamicPressure"] - 5777.1) <= 0.05 + 5777.1 * 1e-5, y["dynamicPressure"]  # uera.md q


def test_temperature_offset_shifts_temperature_not_pressure(make_slave):
    # temperatureOffset: "ISA temperature deviation (pressure follows the
    # standard atmosphere)"; isa.md h = 5000 m row.
    y = _air_data_at_start(make_slave, {"altitude0": 5000.0, "temperatureOffset": 10.0})
    assert abs(y["staticTemperature"] - (255.6755 + 10.0)) <= SMOOTH_REL * 265.7 + 5e-5, y
    assert abs(y["staticPressure"] - 54048.262) <= SMOOTH_REL * 54048.262 + 5e-4, y
    assert rel(y["density"], y["staticPressure"] / (R_AIR * y["staticTemperature"])) < 1e-12, y
