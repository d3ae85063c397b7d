import pytest

from tbm_rig_ros.plc import PlcInputError, parse_program
from tbm_rig_ros.plc.program import scale_program

GOOD = """
name: t
interference_um: 30
steps:
  - {name: up, thrust_n: 0, speed_rpm: 20, duration_s: 5}
  - {name: cut, thrust_n: 5000, speed_rpm: 20, clamp_mpa: 10, duration_s: 120}
"""


def test_parses_steps_and_total_duration():
    program = parse_program(GOOD)
    assert [s.name for s in program.steps] == ["up", "cut"]
    assert program.duration_s == 125.0
    assert program.steps[0].clamp_mpa == 10.0  # default clamp
    assert program.steps[1].duration_ns == 120_000_000_000
    assert program.interference_um == 30.0


@pytest.mark.parametrize("step, fragment", [
    ("{name: cut, thrust_n: 9000, speed_rpm: 20, duration_s: 5}", "step 0 (cut): thrust_n=9000 N refused: allowed 0 (unloaded) or 2000–8000 N"),
    ("{name: cut, thrust_n: 1000, speed_rpm: 20, duration_s: 5}", "thrust_n=1000 N refused"),
    ("{thrust_n: 5000, speed_rpm: 45, duration_s: 5}", "step 0: speed_rpm=45 rpm refused: allowed 0 (stopped) or 10–40 rpm"),
    ("{thrust_n: 5000, speed_rpm: 20, clamp_mpa: 14, duration_s: 5}", "clamp_mpa=14 MPa refused: allowed 0–13 MPa"),
    ("{thrust_n: 5000, speed_rpm: 20, clamp_mpa: 5, duration_s: 5}", "needs clamp_mpa ≥ 8 MPa"),
    ("{thrust_n: 5000, speed_rpm: 0, duration_s: 5}", "needs the cutter turning"),
    ("{thrust_n: 5000, speed_rpm: 20, duration_s: 0}", "duration_s=0 s refused"),
    ("{thrust_n: 5000, speed_rpm: 20}", "missing field 'duration_s'"),
    ("{thrust_n: 5000, speed_rpm: 20, duration_s: 5, pressure: 3}", "unknown field(s) ['pressure']"),
    ("{thrust_n: high, speed_rpm: 20, duration_s: 5}", "thrust_n='high' is not a number"),
])
def test_bad_step_is_refused_naming_step_and_field(step, fragment):
    with pytest.raises(PlcInputError) as info:
        parse_program(f"steps:\n  - {step}\n")
    assert fragment in str(info.value)


def test_error_names_the_failing_step_index():
    text = GOOD + "  - {name: bad, thrust_n: 5000, speed_rpm: 50, duration_s: 1}\n"
    with pytest.raises(PlcInputError, match=r"step 2 \(bad\): speed_rpm=50"):
        parse_program(text)


@pytest.mark.parametrize("text, fragment", [
    ("steps: []", "'steps' must be a non-empty list"),
    ("[1, 2]", "expected a mapping"),
    ("steps: [\n", "not valid YAML"),
    ("interference_um: 99\nsteps: [{thrust_n: 0, speed_rpm: 0, duration_s: 1}]", "interference_um=99 µm refused: allowed -50–60 µm"),
])
def test_bad_program_is_refused(text, fragment):
    with pytest.raises(PlcInputError, match=fragment):
        parse_program(text)


SETUP = """
name: setup
interference_um: 25
sensors: [thermo_body]
steps:
  - {name: load, thrust_n: 5000, speed_rpm: 20, duration_s: 30}
  - {name: set-up-35um, thrust_n: 0, speed_rpm: 0, interference_um: 35, duration_s: 60}
  - {name: cool, thrust_n: 0, speed_rpm: 0, duration_s: 7200}
"""


def test_set_up_step_and_sensors_are_parsed_and_survive_as_dict():
    program = parse_program(SETUP)
    assert program.steps[1].interference_um == 35.0
    assert program.steps[0].interference_um is None
    assert program.sensors == ("thermo_body",)
    assert parse_program(program.as_dict()) == program


def test_interference_set_up_needs_the_cutter_stopped_and_unloaded():
    bad = SETUP.replace("{name: set-up-35um, thrust_n: 0, speed_rpm: 0", "{name: set-up-35um, thrust_n: 0, speed_rpm: 20")
    with pytest.raises(PlcInputError, match=r"step 1 \(set-up-35um\): interference_um set-up needs .*speed_rpm=20"):
        parse_program(bad)


def test_set_up_interference_out_of_range_names_step_field_and_range():
    with pytest.raises(PlcInputError, match=r"step 1 \(set-up-35um\): interference_um=99 µm refused: allowed -50–60 µm"):
        parse_program(SETUP.replace("interference_um: 35", "interference_um: 99"))


def test_unknown_sensor_is_refused_with_the_allowed_names():
    with pytest.raises(PlcInputError, match=r"sensors \['dh5980_z'\] unknown; allowed \['dh5980_x', 'dh5980_y', 'thermo_body'\]"):
        parse_program(SETUP.replace("[thermo_body]", "[dh5980_z]"))


def test_scale_program_shortens_holds_and_cooling_but_not_short_steps():
    scaled = scale_program(parse_program(SETUP), 0.1)
    assert [s.duration_s for s in scaled.steps] == [30.0, 60.0, 720.0]
    with pytest.raises(PlcInputError, match="factor=0 refused"):
        scale_program(parse_program(SETUP), 0.0)


@pytest.mark.parametrize("text, message", [
    ("steps: [{name: cut, thrust_n: .nan, speed_rpm: 20, duration_s: 5}]",
     "step 0 (cut): thrust_n=nan refused: not a finite number"),
    ("steps: [{thrust_n: 5000, speed_rpm: .inf, duration_s: 5}]",
     "step 0: speed_rpm=inf refused: not a finite number"),
    ("steps: [{thrust_n: 5000, speed_rpm: 20, clamp_mpa: -.inf, duration_s: 5}]",
     "step 0: clamp_mpa=-inf refused: not a finite number"),
    ("steps: [{thrust_n: 5000, speed_rpm: 20, duration_s: .nan}]",
     "step 0: duration_s=nan refused: not a finite number"),
    ("steps: [{thrust_n: 5000, speed_rpm: 20, duration_s: .inf}]",
     "step 0: duration_s=inf refused: not a finite number"),
    ("steps: [{thrust_n: 0, speed_rpm: 0, interference_um: .nan, duration_s: 5}]",
     "step 0: interference_um=nan refused: not a finite number"),
    ("interference_um: -.inf\nsteps: [{thrust_n: 0, speed_rpm: 0, duration_s: 5}]",
     "program: interference_um=-inf refused: not a finite number"),
])
def test_values_that_are_not_finite_are_refused_naming_step_and_field(text, message):
    with pytest.raises(PlcInputError) as info:
        parse_program(text)
    assert str(info.value) == message


def test_a_scale_factor_that_is_not_finite_is_refused():
    with pytest.raises(PlcInputError, match="factor=nan refused"):
        scale_program(parse_program(SETUP), float("nan"))
