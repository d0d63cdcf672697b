"""Raw call sequences through fmpy's FMU2Slave: FMU state get/set and
serialization round trips, independent instances in one process, reset.
All comparisons are bit-identical (==): the FMU is deterministic and a restored
state must continue exactly as the original.
"""

import math

from conftest import OK, finite


def outputs_of(pointmass):
    return [v.name for v in pointmass.md.modelVariables if v.causality == "output"]


def manoeuvre(trim_alpha, trim_thrust):
    """Inputs as functions of time: thrust, alpha and bank all moving, fuel burning."""
    def inputs(t):
        return {
            "thrust[1]": trim_thrust * (1.0 + 0.1 * math.sin(0.1 * t)),
            "thrust[2]": 200.0 * math.sin(0.3 * t),
            "thrust[3]": -100.0 * math.cos(0.2 * t),
            "fuelFlow": 0.18,  # ≈ 646 kg/h, uera.md cruise fuel flow
            "alphaCommand": trim_alpha + 0.01 * math.sin(0.2 * t),
            "bankAngleCommand": 0.3 * math.sin(0.05 * t),
        }
    return inputs


def start(s, params=None):
    s.setup()
    s.enter_init(params)
    a, t = s.get(["trimAlpha", "trimThrust"])
    s.exit_init()
    return manoeuvre(a, t)


def test_get_set_fmu_state_continues_bit_identically(make_slave, pointmass):
    outs = outputs_of(pointmass)
    s = make_slave()
    u = start(s)
    s.run(50.0, 0.01, inputs=u)
    state = s.fmu.getFMUstate()
    t1, first = s.run(100.0, 0.01, outs, inputs=u, every=10)
    assert len(first) == 500 and all(finite(r) for r in first)
    end_first = s.get(outs)

    assert s.raw("fmi2SetFMUstate", state) == OK, s.log_text()
    assert s.get1("position[1]") != end_first[outs.index("position[1]")], \
        "setFMUstate did not restore the position at t = 50 s"
    st, t_restored = s.last_successful_time()
    assert st == OK and t_restored == 50.0, f"lastSuccessfulTime after setFMUstate: {t_restored}"
    s.time = 50.0
    t2, second = s.run(100.0, 0.01, outs, inputs=u, every=10)
    assert t1 == t2
    diff = [(t, outs[j], a[j], b[j]) for t, a, b in zip(t1, first, second)
            for j in range(len(outs)) if a[j] != b[j]]
    assert not diff, f"{len(diff)} values differ after setFMUstate, first: {diff[:5]}"

    # Serialize → a fresh instance → deserialize + set → same continuation.
    data = s.fmu.serializeFMUstate(state)
    assert len(data) > 0
    s.fmu.freeFMUstate(state)
    other = make_slave(name="restored")
    start(other)
    restored = other.fmu.deSerializeFMUstate(data)
    assert other.raw("fmi2SetFMUstate", restored) == OK, other.log_text()
    other.time = 50.0
    t3, third = other.run(100.0, 0.01, outs, inputs=u, every=10)
    diff = [(t, outs[j], a[j], b[j]) for t, a, b in zip(t1, first, third)
            for j in range(len(outs)) if a[j] != b[j]]
    assert not diff, f"{len(diff)} values differ after deserialization, first: {diff[:5]}"
    other.fmu.freeFMUstate(restored)


def test_serialized_state_carries_parameters(make_slave, pointmass):
    # The serialized state is self-describing: a fresh instance initialised
    # with default parameters continues the state of one with other parameters.
    outs = outputs_of(pointmass)
    params = {"mass0": 18000.0, "CD0": 0.04, "altitude0": 3000.0}
    s = make_slave()
    u = start(s, params)
    s.run(20.0, 0.01, inputs=u)
    state = s.fmu.getFMUstate()
    _, first = s.run(40.0, 0.01, outs, inputs=u, every=50)
    data = s.fmu.serializeFMUstate(state)
    other = make_slave(name="defaults")
    start(other)
    st = other.fmu.deSerializeFMUstate(data)
    assert other.raw("fmi2SetFMUstate", st) == OK, other.log_text()
    assert other.get(["mass0", "CD0", "altitude0"]) == list(params.values())
    other.time = 20.0
    _, second = other.run(40.0, 0.01, outs, inputs=u, every=50)
    assert first == second, "continuation from a deserialized state differs"


def test_corrupted_serialized_state_is_rejected(make_slave):
    import ctypes
    s = make_slave()
    start(s)
    s.run(1.0, 0.01)
    state = s.fmu.getFMUstate()
    data = bytearray(s.fmu.serializeFMUstate(state))
    data[len(data) // 2] ^= 0xFF
    buf = ctypes.create_string_buffer(bytes(data), len(data))
    out = ctypes.c_void_p()
    n = len(s.messages)
    status = s.raw("fmi2DeSerializeFMUstate", buf, len(data), ctypes.byref(out))
    assert status == 3, f"corrupted state: status {status}\n{s.log_text(n)}"
    assert "checksum" in s.log_text(n).lower() or "serialized" in s.log_text(n).lower(), s.log_text(n)
    assert s.do_step(1.0, 0.01) == OK, s.log_text()


def _solo(make_slave, name, params, outs, t_end):
    s = make_slave(name=name)
    u = start(s, params)
    _, rows = s.run(t_end, 0.01, outs, inputs=u)
    return rows


def test_two_instances_interleaved_equal_each_alone(make_slave, pointmass):
    outs = outputs_of(pointmass)
    pa = {"mass0": 21000.0}
    pb = {"mass0": 17000.0, "altitude0": 4000.0, "airspeed0": 120.0}
    a, b = make_slave(name="A"), make_slave(name="B")
    ua, ub = start(a, pa), start(b, pb)
    h, n = 0.01, 3000
    ra, rb = [], []
    for i in range(n):
        ra += a.run((i + 1) * h, h, outs, inputs=ua, t0=i * h)[1]
        rb += b.run((i + 1) * h, h, outs, inputs=ub, t0=i * h)[1]
    assert len(ra) == len(rb) == n
    sa = _solo(make_slave, "A alone", pa, outs, 30.0)
    sb = _solo(make_slave, "B alone", pb, outs, 30.0)
    assert ra[-1] != rb[-1], "the two instances should fly differently"
    da = sum(x != y for r1, r2 in zip(ra, sa) for x, y in zip(r1, r2))
    db = sum(x != y for r1, r2 in zip(rb, sb) for x, y in zip(r1, r2))
    assert da == 0 and db == 0, \
        f"interleaved vs alone: {da} values of A and {db} of B differ; last A {ra[-1][:3]} vs {sa[-1][:3]}"


def test_reset_then_second_run_equals_first(make_slave, pointmass):
    outs = outputs_of(pointmass)
    params = {"mass0": 19000.0, "heading0": 0.5, "north0": 100.0}
    s = make_slave()
    u = start(s, params)
    _, first = s.run(30.0, 0.01, outs, inputs=u, every=5)
    assert s.raw("fmi2Terminate") == OK, s.log_text()
    assert s.raw("fmi2Reset") == OK, s.log_text()
    # After reset, parameters are back at their start values (21000 kg, uera.md).
    s.setup()
    s.enter_init()
    assert s.get1("mass0") == 21000.0, s.get1("mass0")
    s.exit_init()
    assert s.raw("fmi2Reset") == OK, s.log_text()
    u2 = start(s, params)
    _, second = s.run(30.0, 0.01, outs, inputs=u2, every=5)
    diff = sum(x != y for r1, r2 in zip(first, second) for x, y in zip(r1, r2))
    assert len(first) == len(second) == 600 and diff == 0, \
        f"{diff} values differ between the run before and after fmi2Reset"


def test_instances_on_two_threads_equal_each_alone(make_slave, pointmass):
    # DESIGN.md §3: instances on different threads give identical results
    # to one instance alone (ctypes releases the GIL during each call).
    import threading
    outs = outputs_of(pointmass)
    pa = {"mass0": 20000.0}
    pb = {"mass0": 16000.0, "altitude0": 2000.0}
    a, b = make_slave(name="thread A"), make_slave(name="thread B")
    ua, ub = start(a, pa), start(b, pb)
    results, errors = {}, []

    def work(key, s, u):
        try:
            results[key] = s.run(20.0, 0.01, outs, inputs=u)[1]
        except BaseException as e:  # reported below
            errors.append(repr(e))

    threads = [threading.Thread(target=work, args=("A", a, ua)),
               threading.Thread(target=work, args=("B", b, ub))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors, errors
    assert results["A"] == _solo(make_slave, "A alone", pa, outs, 20.0), "thread A differs from A alone"
    assert results["B"] == _solo(make_slave, "B alone", pb, outs, 20.0), "thread B differs from B alone"
