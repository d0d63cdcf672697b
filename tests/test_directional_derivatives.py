"""fmi2GetDirectionalDerivative.

After initialisation: the ModelStructure declares every output with
dependencies="" (no direct feedthrough: alpha and bank follow their commands
through lags, thrust and fuel flow act through the state). So ∂output/∂input
must be exactly zero, and — the same fact seen from the master — setting an
input must not change any output before the next doStep.

In initialisation mode: ∂trimThrust/∂mass0 and ∂trimAlpha/∂mass0 against a
central finite difference of two separate initialisations.
"""

import ctypes

import pytest

from conftest import ERROR, OK

INPUTS = ["thrust[1]", "thrust[2]", "thrust[3]", "fuelFlow", "alphaCommand", "bankAngleCommand"]
# Values to set each input to (away from the start values 0).
NEW_VALUES = {"thrust[1]": 30000.0, "thrust[2]": 5000.0, "thrust[3]": -8000.0,
              "fuelFlow": 0.5, "alphaCommand": 0.1, "bankAngleCommand": 0.4}


def directional_derivative(s, unknowns, knowns, seeds):
    vu = (ctypes.c_uint * len(unknowns))(*s.info.vrs(unknowns))
    vk = (ctypes.c_uint * len(knowns))(*s.info.vrs(knowns))
    dv = (ctypes.c_double * len(knowns))(*seeds)
    out = (ctypes.c_double * len(unknowns))()
    st = s.raw("fmi2GetDirectionalDerivative", vu, len(unknowns), vk, len(knowns), dv, out)
    return st, list(out)


def outputs_of(pointmass):
    return [v.name for v in pointmass.md.modelVariables if v.causality == "output"]


@pytest.mark.parametrize("known", INPUTS)
def test_outputs_do_not_depend_directly_on_inputs(make_slave, pointmass, known):
    outs = outputs_of(pointmass)
    s = make_slave()
    s.initialize()
    s.run(1.0, 0.01)
    st, d = directional_derivative(s, outs, [known], [1.0])
    assert st == OK, s.log_text()
    nonzero = {o: x for o, x in zip(outs, d) if x != 0.0}
    assert not nonzero, (f"ModelStructure says no output depends directly on {known}, "
                         f"but d(output)/d({known}) = {nonzero}")


@pytest.mark.parametrize("known", INPUTS)
def test_setting_an_input_changes_no_output_before_the_step(make_slave, pointmass, known):
    outs = outputs_of(pointmass)
    s = make_slave()
    s.initialize()
    s.run(1.0, 0.01)
    before = s.get(outs)
    s.set({known: NEW_VALUES[known]})
    after = s.get(outs)
    changed = {o: (a, b) for o, a, b in zip(outs, before, after) if a != b}
    assert not changed, (f"setting {known} = {NEW_VALUES[known]} changed outputs without a step "
                         f"(direct feedthrough, contrary to dependencies=\"\"): {changed}")


def test_directional_derivative_with_respect_to_an_output_is_refused(make_slave):
    s = make_slave()
    s.initialize()
    n = len(s.messages)
    st, _ = directional_derivative(s, ["altitude"], ["trueAirspeed"], [1.0])
    assert st == ERROR, f"an output as a known: status {st}"
    assert "trueairspeed" in s.log_text(n).lower(), s.log_text(n)


def _trim(make_slave, mass0):
    s = make_slave(name=f"m={mass0}")
    s.setup()
    s.enter_init({"mass0": mass0})
    vals = s.get(["trimThrust", "trimAlpha"])
    s.exit_init()
    s.free()
    return vals


def test_trim_sensitivities_in_initialization_mode(make_slave):
    m = 21000.0
    s = make_slave()
    s.setup()
    s.enter_init({"mass0": m})
    st, (dT, dA) = directional_derivative(s, ["trimThrust", "trimAlpha"], ["mass0"], [1.0])
    assert st == OK, s.log_text()
    s.exit_init()
    # Our own central difference, two separate initialisations, δm = 10 kg:
    # truncation error ~ (δm/m)² ≈ 2e-7, trim convergence error (residual
    # < 1e-9·W) over δm/m = 5e-4 → < 1e-5 relative: well inside 5e-3.
    dm = 10.0
    tp, ap = _trim(make_slave, m + dm)
    tm, am = _trim(make_slave, m - dm)
    fd_T, fd_A = (tp - tm) / (2 * dm), (ap - am) / (2 * dm)
    assert fd_T > 0 and fd_A > 0, (fd_T, fd_A)  # heavier → more alpha and more induced drag
    assert abs(dT / fd_T - 1) < 5e-3, f"d trimThrust/d mass0: FMU {dT} N/kg, finite difference {fd_T}"
    assert abs(dA / fd_A - 1) < 5e-3, f"d trimAlpha/d mass0: FMU {dA} rad/kg, finite difference {fd_A}"
    # Seeds scale linearly
    s2 = make_slave(name="seed 2")
    s2.setup()
    s2.enter_init({"mass0": m})
    st, (dT2, _) = directional_derivative(s2, ["trimThrust", "trimAlpha"], ["mass0"], [2.0])
    assert st == OK and abs(dT2 / (2 * fd_T) - 1) < 5e-3, (dT2, fd_T)
