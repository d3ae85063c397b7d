import pytest

from tbm_rig_ros.plc import Mode, PlcInputError, PlcLogic, parse_program
from tbm_rig_ros.plc.logic import Ramps

S = 1_000_000_000
TICK = S // 10


def run(logic, until_s, start_s=0.0, temperature=25.0):
    """Ticks every 0.1 s from `start_s` to `until_s`, a probe reading with each."""
    snap = None
    for k in range(round(start_s * 10), round(until_s * 10) + 1):
        logic.read_probe(k * TICK, temperature)
        snap = logic.tick(k * TICK)
    return snap


def program(thrust=5000, speed=20, duration=30):
    return parse_program({"steps": [{"thrust_n": thrust, "speed_rpm": speed, "duration_s": duration}]})


def test_thrust_waits_for_clamp_and_speed_then_ramps_at_its_rate():
    logic = PlcLogic(ramps=Ramps(thrust_n_per_s=1000, speed_rpm_per_s=10, clamp_mpa_per_s=5))
    logic.run_program(program())
    # clamp reaches 8 MPa in the tick ending at 1.6 s (speed passed 10 rpm at 1.0 s), so thrust
    # rises by 100 N per 0.1 s tick from that tick on: 10 ticks up to 2.5 s
    assert run(logic, 1.5).thrust_n == 0.0
    snap = run(logic, 2.5, start_s=1.6)
    assert snap.thrust_n == pytest.approx(1000.0, abs=1e-6)
    snap = run(logic, 10.0, start_s=2.6)
    assert snap.thrust_n == 5000.0 and snap.speed_rpm == 20.0
    assert snap.thrust_pressure_mpa == pytest.approx(10.0)  # 5000 N / 5 cm²


def test_program_completes_then_ramps_down_and_counts():
    logic = PlcLogic()
    logic.run_program(program(duration=10))
    snap = run(logic, 9.9)
    assert snap.programs_completed == 0 and snap.program_name != ""
    snap = run(logic, 10.0, start_s=10.0)
    assert snap.programs_completed == 1 and snap.mode == Mode.STOPPING
    snap = run(logic, 30.0, start_s=10.1)
    assert snap.mode == Mode.IDLE and snap.thrust_n == 0.0 and snap.speed_rpm == 0.0


def test_speed_is_held_until_the_thrust_is_off():
    logic = PlcLogic(ramps=Ramps(thrust_n_per_s=1000, speed_rpm_per_s=100))
    logic.run_program(program(duration=10))
    run(logic, 10.0)
    snap = run(logic, 11.0, start_s=10.1)
    assert 0.0 < snap.thrust_n < 5000.0
    assert snap.speed_rpm >= 10.0


def test_estop_ramps_thrust_to_zero_fast_and_latches():
    logic = PlcLogic(ramps=Ramps(estop_thrust_n_per_s=8000))
    logic.run_program(program())
    run(logic, 15.0)
    logic.estop()
    snap = run(logic, 15.5, start_s=15.1)
    assert snap.thrust_n == pytest.approx(1000.0, abs=1e-6)  # 5000 − 5 ticks × 800 N
    snap = run(logic, 20.0, start_s=15.6)
    assert snap.mode == Mode.ESTOP and snap.estop_latched and snap.thrust_n == 0.0
    with pytest.raises(PlcInputError, match="ESTOP"):
        logic.run_program(program())
    logic.start()
    assert not logic.estop_latched


def test_over_temperature_faults():
    logic = PlcLogic()
    logic.run_program(program())
    run(logic, 10.0)
    snap = run(logic, 10.2, start_s=10.1, temperature=130.0)
    assert snap.mode == Mode.FAULT and snap.status == "FAULT: over-temperature: body 130.0 °C > 120 °C"


def test_interference_cannot_change_under_load():
    logic = PlcLogic()
    logic.run_program(program())
    run(logic, 10.0)
    with pytest.raises(PlcInputError, match="only change while"):
        logic.set_interference(25.0)


@pytest.mark.parametrize("kwargs, fragment", [
    ({"thrust_n": 99999}, "thrust_setpoint_n=99999 N refused"),
    ({"speed_rpm": 5}, "speed_setpoint_rpm=5 rpm refused"),
    ({"clamp_mpa": -1}, "clamp_setpoint_mpa=-1 MPa refused"),
])
def test_bad_setpoints_raise(kwargs, fragment):
    with pytest.raises(PlcInputError, match=fragment):
        PlcLogic().set_setpoints(**kwargs)


def test_set_up_step_installs_the_fit_only_once_the_cutter_is_stopped_and_unloaded():
    logic = PlcLogic(interference_um=25.0)
    logic.run_program(parse_program({"steps": [
        {"name": "load", "thrust_n": 5000, "speed_rpm": 20, "duration_s": 20},
        {"name": "set-up", "thrust_n": 0, "speed_rpm": 0, "interference_um": 35, "duration_s": 30}]}))
    snap = run(logic, 19.9)
    assert snap.thrust_n == 5000.0 and snap.interference_um == 25.0
    # thrust ramps down at 1000 N/s (5 s), then speed at 10 rpm/s (2 s): still 25 µm at 26 s
    snap = run(logic, 26.0, start_s=20.0)
    assert snap.speed_rpm > 0.0 and snap.interference_um == 25.0
    snap = run(logic, 28.0, start_s=26.1)
    assert snap.thrust_n == 0.0 and snap.speed_rpm == 0.0 and snap.interference_um == 35.0


def test_the_installed_fit_comes_from_the_limits_unless_given():
    from tbm_rig_ros.plc import RigLimits
    assert PlcLogic().interference_um == 30.0   # the paper's optimum (Sec. 3.4), the rig's default
    assert PlcLogic(limits=RigLimits(interference_installed_um=35.0)).interference_um == 35.0
    assert PlcLogic(interference_um=-5.0).interference_um == -5.0
    with pytest.raises(PlcInputError, match="interference_um=70"):
        PlcLogic(limits=RigLimits(interference_installed_um=70.0))
