"""Illegal calls and bad values through the raw C API (fmpy's ctypes functions,
so we see the status codes): each must return fmi2Error (3) and log a message
naming the problem, leave the instance unchanged, and the next legal call must
succeed. Also fmi2Discard when the aircraft cannot fly any more (V → 0), and
the lastSuccessfulTime status.
"""

import ctypes
import math

import pytest

from conftest import DISCARD, ERROR, OK, finite


def expect_error(s, status, since, *needles):
    """status is fmi2Error and a message with status fmi2Error logged since
    message index ``since`` contains every needle (case-insensitive)."""
    log = s.log_text(since)
    assert status == ERROR, f"expected fmi2Error (3), got {status}\nlog:\n{log}"
    errors = [m.lower() for st, _, m in s.messages[since:] if st == ERROR]
    assert errors, f"no message with status fmi2Error was logged; log:\n{log}"
    missing = [n for n in needles if not any(n.lower() in m for m in errors)]
    assert not missing, f"no error message mentions {missing}; log:\n{log}"


def initialized(make_slave, params=None, stop=None):
    s = make_slave()
    s.setup(stop=stop)
    s.enter_init(params)
    s.exit_init()
    return s


def test_wrong_guid_is_refused_with_a_logged_reason(make_slave):
    s = make_slave(guid="{00000000-0000-0000-0000-000000000000}", instantiate=False)
    with pytest.raises(Exception, match="instantiate"):
        s.instantiate()  # fmi2Instantiate returned NULL
    assert s.fmu.component is None
    log = s.log_text()
    assert "guid" in log.lower(), f"the logger was not told why: {log!r}"
    assert "00000000-0000-0000-0000-000000000000" in log, log
    # another instance with the right GUID in the same process is fine
    good = make_slave(name="good")
    good.initialize()
    assert good.do_step(0.0, 0.01) == OK, good.log_text()


def test_do_step_before_initialization(make_slave):
    s = make_slave()
    n = len(s.messages)
    expect_error(s, s.do_step(0.0, 0.01), n, "fmi2DoStep", "instantiated")
    s.setup()
    assert s.raw("fmi2EnterInitializationMode") == OK, s.log_text()
    n = len(s.messages)
    expect_error(s, s.do_step(0.0, 0.01), n, "fmi2DoStep", "initializationMode")
    assert s.raw("fmi2ExitInitializationMode") == OK, s.log_text()
    assert s.do_step(0.0, 0.01) == OK, s.log_text()


def test_setting_a_fixed_parameter_after_initialization(make_slave):
    s = initialized(make_slave)
    before = s.get(["mass0", "mass"])
    n = len(s.messages)
    expect_error(s, s.set_real(["mass0"], [15000.0]), n, "mass0")
    assert s.get(["mass0", "mass"]) == before, "mass0 changed although the call was refused"
    assert s.do_step(0.0, 0.01) == OK, s.log_text()
    # a tunable parameter may be set between steps
    assert s.set_real(["temperatureOffset"], [5.0]) == OK, s.log_text()
    assert s.do_step(0.01, 0.01) == OK, s.log_text()


def test_unknown_value_reference_in_get_and_set_real(make_slave, pointmass):
    s = initialized(make_slave)
    assert 9999 not in pointmass.vr.values()
    vr = (ctypes.c_uint * 1)(9999)
    val = (ctypes.c_double * 1)(0.0)
    n = len(s.messages)
    expect_error(s, s.raw("fmi2GetReal", vr, 1, val), n, "9999")
    n = len(s.messages)
    expect_error(s, s.raw("fmi2SetReal", vr, 1, val), n, "9999")
    # a set mixing a good and an unknown reference changes nothing
    thrust_before = s.get1("thrust[1]")
    n = len(s.messages)
    expect_error(s, s.set_real_vr([pointmass.vr["thrust[1]"], 9999], [1234.0, 1.0]), n, "9999")
    assert s.get1("thrust[1]") == thrust_before, "partial write before the refusal"
    st, _ = s.get_real_status(["altitude"])
    assert st == OK, s.log_text()
    assert s.do_step(0.0, 0.01) == OK, s.log_text()


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf], ids=["nan", "inf", "-inf"])
def test_non_finite_input_is_refused_and_changes_nothing(make_slave, bad):
    s = initialized(make_slave)
    s.set({"thrust[1]": 12000.0})
    assert s.do_step(0.0, 0.01) == OK, s.log_text()
    before = s.get(["altitude", "trueAirspeed", "position[1]"])
    n = len(s.messages)
    expect_error(s, s.set_real(["thrust[1]"], [bad]), n, "thrust[1]")
    assert s.get1("thrust[1]") == 12000.0, f"thrust[1] read back {s.get1('thrust[1]')}"
    # all-or-nothing: a good value next to a bad one is not written either
    n = len(s.messages)
    expect_error(s, s.set_real(["thrust[2]", "thrust[1]"], [500.0, bad]), n, "thrust[1]")
    assert s.get(["thrust[1]", "thrust[2]"]) == [12000.0, 0.0]
    assert s.get(["altitude", "trueAirspeed", "position[1]"]) == before
    assert s.do_step(0.01, 0.01) == OK, s.log_text()
    after = s.get(["altitude", "trueAirspeed", "position[1]"])
    assert finite(after) and after[2] > before[2], (before, after)


@pytest.mark.parametrize("h", [0.0, -0.01])
def test_non_positive_step_size(make_slave, h):
    s = initialized(make_slave)
    assert s.do_step(0.0, 0.01) == OK, s.log_text()
    before = s.get(["position[1]"])
    n = len(s.messages)
    expect_error(s, s.do_step(0.01, h), n, "communicationStepSize")
    assert s.get(["position[1]"]) == before
    st, t = s.last_successful_time()
    assert st == OK and abs(t - 0.01) < 1e-15, (st, t)
    assert s.do_step(0.01, 0.01) == OK, s.log_text()


@pytest.mark.parametrize("t", [0.5, 0.0, 0.02], ids=["ahead", "back", "one-step-ahead"])
def test_communication_point_must_match(make_slave, t):
    s = initialized(make_slave)
    assert s.do_step(0.0, 0.01) == OK, s.log_text()
    n = len(s.messages)
    expect_error(s, s.do_step(t, 0.01), n, "currentCommunicationPoint")
    assert s.do_step(0.01, 0.01) == OK, s.log_text()


def test_step_past_stop_time(make_slave):
    s = initialized(make_slave, stop=0.05)
    s.run(0.05, 0.01)
    n = len(s.messages)
    expect_error(s, s.do_step(0.05, 0.01), n, "stopTime")
    st, t = s.last_successful_time()
    assert st == OK and abs(t - 0.05) < 1e-12, (st, t)
    st, _ = s.get_real_status(["altitude"])
    assert st == OK
    assert s.raw("fmi2Terminate") == OK, s.log_text()


def test_step_straddling_stop_time(make_slave):
    s = initialized(make_slave, stop=0.05)
    s.run(0.04, 0.01)
    n = len(s.messages)
    expect_error(s, s.do_step(0.04, 0.02), n, "stopTime")
    assert s.do_step(0.04, 0.01) == OK, s.log_text()


def test_last_successful_time_follows_the_steps(make_slave):
    s = initialized(make_slave)
    for k, t_end in enumerate([0.5, 1.0, 3.7]):
        s.run(t_end, 0.01 if k < 2 else 0.1)
        st, t = s.last_successful_time()
        assert st == OK, s.log_text()
        assert abs(t - t_end) < 1e-12, f"lastSuccessfulTime {t!r}, current time {t_end}"


def test_aircraft_stopping_gives_discard_and_state_restore_recovers(make_slave, pointmass):
    # V → 0: huge drag (CD0 = 2) and reverse thrust of three times the weight
    # (more than gravity can give back even in a vertical dive). The
    # point-mass equations are singular at V = 0 (γ̇, χ̇ ∝ 1/V) and at
    # |γ| = π/2 (χ̇ ∝ 1/cos γ), which the aircraft tumbles into as V → 0; the
    # FMU must discard the step that would get there, keep the state, and let
    # the master go back to an earlier state. (With thrust 0 and high alpha
    # alone the draggy aircraft just settles into a steady steep glide at
    # ~60 m/s and never stops.)
    outs = [v.name for v in pointmass.md.modelVariables if v.causality == "output"]
    s = initialized(make_slave, {"CD0": 2.0})
    v0 = s.get1("trueAirspeed")
    s.set({"thrust[1]": -3.0 * 21000.0 * 9.81, "alphaCommand": 0.05})
    s.run(0.5, 0.01)
    early = s.fmu.getFMUstate()
    early_outputs = s.get(outs)
    h, t, status = 0.01, 0.5, OK
    for i in range(50, 12000):  # at most 120 s
        t = i * h
        pre = s.get(outs)
        n = len(s.messages)
        status = s.do_step(t, h)
        if status != OK:
            break
    assert status == DISCARD, f"expected fmi2Discard (2) at t = {t}, got {status}\n{s.log_text(n)}"
    v_pre = pre[outs.index("trueAirspeed")]
    assert v_pre < 0.5 * v0, f"the aircraft should have slowed down: V = {v_pre} m/s at t = {t}"
    post = s.get(outs)
    assert finite(post), f"non-finite outputs after the discarded step: {post}"
    changed = [(o, a, b) for o, a, b in zip(outs, pre, post) if a != b]
    assert not changed, f"outputs changed by the discarded step: {changed[:5]}"
    st, lst = s.last_successful_time()
    assert st == OK and lst == pytest.approx(t, abs=1e-12), \
        f"lastSuccessfulTime {lst}, time before the failing step {t}"
    log = s.log_text(n)
    assert any(m[0] == DISCARD for m in s.messages[n:]), f"no discard message logged: {log}"
    # doStep is not allowed in stepFailed (FMI 2.0 §4.2.4)
    n = len(s.messages)
    expect_error(s, s.do_step(t, h), n, "fmi2DoStep")
    # back to t = 0.5 s: continue with OK steps, from exactly the saved outputs
    assert s.raw("fmi2SetFMUstate", early) == OK, s.log_text()
    assert s.get(outs) == early_outputs
    st, lst = s.last_successful_time()
    assert st == OK and lst == pytest.approx(0.5, abs=1e-12), lst
    s.set({"alphaCommand": 0.05})
    s.time = 0.5
    _, rows = s.run(1.0, 0.01, ["trueAirspeed"])
    assert len(rows) == 50 and all(r[0] > 0 for r in rows)
    s.fmu.freeFMUstate(early)
