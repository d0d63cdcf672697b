"""Sanity of the committed ELHASPA propeller table (models/elhaspa/resources/propeller.json).

The table comes from scripts/prop/run.sh (NeuralFoil polars + blade-element
momentum); these checks need only numpy. The densities are the independent ISA
values of shared/reference/isa.md (geometric altitude), not our own ISA code.
"""

from __future__ import annotations

import itertools
import json
import math

import numpy as np
import pytest

from conftest import REPO

PATH = REPO / "models" / "elhaspa" / "resources" / "propeller.json"

# isa.md, "Exact ISA at geometric altitude h": rho [kg/m^3]
RHO = {0: 1.225000, 1000: 1.111660, 2000: 1.006554, 5000: 0.736429,
       8000: 0.525786, 11000: 0.364801, 15000: 0.194755, 20000: 0.088910}


@pytest.fixture(scope="module")
def prop():
    data = json.loads(PATH.read_text())
    grid = data["grid"]
    w, v, h = (np.array(grid[k], dtype=float) for k in ("speed", "airspeed", "altitude"))
    return {"data": data, "w": w, "v": v, "h": h,
            "T": np.array(data["thrust"], dtype=float),
            "Q": np.array(data["torque"], dtype=float)}


def node(axis, value):
    idx = np.nonzero(axis == value)[0]
    assert len(idx) == 1, f"{value} is not a grid node"
    return int(idx[0])


def test_format_and_geometry(prop):
    d = prop["data"]
    assert d["format"] == "fmu-export/elhaspa-propeller"
    assert d["version"] == 1
    assert "neuralfoil 0.3.3" in d["source"]
    assert "ISA" in d["conventions"]
    g = d["geometry"]
    assert g["blades"] == 2
    assert g["diameter"] == pytest.approx(1.8, abs=0.1)
    r, c, tw = (np.array(g[k]) for k in ("radius", "chord", "twist_deg"))
    assert len(r) == len(c) == len(tw) >= 10
    assert np.all(np.diff(r) > 0)
    assert g["hub_radius"] < r[0] and r[-1] < g["diameter"] / 2
    assert np.all(c > 0) and c.max() < 0.2 * g["diameter"]
    assert np.all((tw > 0) & (tw < 90))
    assert g["design"]["altitude"] == 15000 and g["design"]["airspeed"] == 20


def test_grid_and_shapes(prop):
    for k in ("w", "v", "h"):
        assert np.all(np.diff(prop[k]) > 0), k
    assert prop["w"][0] == 0 and prop["v"][0] == 0 and prop["h"][0] == 0
    shape = (len(prop["w"]), len(prop["v"]), len(prop["h"]))
    assert prop["T"].shape == shape and prop["Q"].shape == shape
    assert 10000 <= prop["T"].size <= 30000  # "about 16 000 points"
    assert np.all(np.isfinite(prop["T"])) and np.all(np.isfinite(prop["Q"]))


def test_zero_speed(prop):
    T, Q = prop["T"], prop["Q"]
    # no rotation and no airspeed: no load at all
    assert np.all(T[0, 0, :] == 0) and np.all(Q[0, 0, :] == 0)
    # stopped propeller in an airstream: drag, and the air tries to turn it
    assert np.all(T[0, 1:, :] < 0) and np.all(Q[0, 1:, :] < 0)
    # thrust and torque vanish continuously towards omega = V = 0
    assert np.all(np.abs(T[1, 0, :]) < 0.01 * np.abs(T[:, 0, :]).max())
    assert np.all(np.abs(T[0, 1, :]) < 0.01 * np.abs(T[0, :, :]).max())


def test_static_thrust_scaling(prop):
    w, h, T = prop["w"], prop["h"], prop["T"]
    for alt in (0, 5000, 15000):
        k = node(h, alt)
        for w1 in (48.0, 96.0):
            ratio = T[node(w, 2 * w1), 0, k] / T[node(w, w1), 0, k]
            assert ratio == pytest.approx(4.0, rel=0.12), (alt, w1)
    # at V = 0 thrust / density is nearly independent of altitude (Re effects only)
    for om in (96.0, 160.0):
        i = node(w, om)
        per_rho = [T[i, 0, node(h, alt)] / rho for alt, rho in RHO.items()]
        assert max(per_rho) / min(per_rho) < 1.06, (om, per_rho)


def test_design_point(prop):
    g = prop["data"]["geometry"]["design"]
    i, j, k = node(prop["w"], g["speed"]), node(prop["v"], g["airspeed"]), node(prop["h"], g["altitude"])
    T, Q = prop["T"][i, j, k], prop["Q"][i, j, k]
    assert T == pytest.approx(g["thrust"], rel=0.03)
    assert 12 <= g["thrust"] <= 18 and 60 <= g["speed"] <= 100
    power = Q * g["speed"]
    assert 300 < power < 450  # shaft power per propeller in level flight at 15 km
    eta = T * g["airspeed"] / power
    assert 0.75 < eta < 0.9


def test_efficiency_below_one(prop):
    w, v, T, Q = prop["w"], prop["v"], prop["T"], prop["Q"]
    P = Q * w[:, None, None]
    useful = T * v[None, :, None]
    driven = P > 1e-3 * np.abs(P).max()
    assert np.all(useful[driven] < P[driven])


def test_power_coefficient_collapses(prop):
    """C_P = P/(rho n^3 D^5) at one advance ratio J = V/(n D), where the Reynolds
    numbers are high (low altitudes, several speeds) and at high altitude with the
    larger speed."""
    w, v, h, Q = prop["w"], prop["v"], prop["h"], prop["Q"]
    D = prop["data"]["geometry"]["diameter"]

    def cp(om, V, alt):
        n = om / (2 * math.pi)
        return Q[node(w, om), node(v, V), node(h, alt)] * om / (RHO[alt] * n**3 * D**5)

    ref = cp(128.0, 40.0, 0)
    pts = [(om, V, alt) for (om, V) in ((64.0, 20.0), (96.0, 30.0), (128.0, 40.0))
           for alt in (0, 1000, 2000, 5000, 8000)]
    pts += [(128.0, 40.0, 11000), (128.0, 40.0, 15000)]
    for p in pts:
        assert cp(*p) == pytest.approx(ref, rel=0.05), p
    # J = V/(n D) is the same for all of them
    assert len({round(V / (om / (2 * math.pi) * D), 12) for om, V, _ in pts}) == 1


def trilinear(prop, X, p):
    idx = []
    for axis, x in zip((prop["w"], prop["v"], prop["h"]), p):
        i = int(np.clip(np.searchsorted(axis, x) - 1, 0, len(axis) - 2))
        idx.append((i, (x - axis[i]) / (axis[i + 1] - axis[i])))
    val, corners = 0.0, []
    for c in itertools.product((0, 1), repeat=3):
        wt = math.prod(t if cc else 1 - t for (_, t), cc in zip(idx, c))
        corner = X[tuple(i + cc for (i, _), cc in zip(idx, c))]
        val += wt * corner
        corners.append(corner)
    return val, max(abs(x) for x in corners)


def test_check_points(prop):
    checks = prop["data"]["check"]
    assert len(checks) >= 40
    for c in checks:
        for key, axis in (("speed", "w"), ("airspeed", "v"), ("altitude", "h")):
            assert prop[axis][0] < c[key] < prop[axis][-1], (key, c)
            assert not np.any(prop[axis] == c[key]), ("check point on a grid plane", c)
        assert math.isfinite(c["thrust"]) and math.isfinite(c["torque"])
        # consistent with the table: even trilinear interpolation gets close
        # (the FMU's C1 interpolation is tested against them in Rust)
        for key, X in (("thrust", prop["T"]), ("torque", prop["Q"])):
            val, scale = trilinear(prop, X, (c["speed"], c["airspeed"], c["altitude"]))
            assert abs(c[key] - val) <= 0.1 * scale + 0.1, (key, c, val)
