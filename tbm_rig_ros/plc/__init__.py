"""Pure logic of the rig's PLC stand-in (no ROS): limits, hydraulics, ramps, interlocks, programs.

| module        | responsibility                                                       |
|---------------|----------------------------------------------------------------------|
| `limits`      | the rig's ranges (Table 2 of the paper) and checks naming the range |
| `program`     | test programs: YAML → validated `Program`, refused before anything moves |
| `faults`      | the faults a programme schedules for rehearsal (`Fault`), checked     |
| `probe`       | the body probe's readings and why one cannot be trusted (value, age)  |
| `logic`       | `PlcLogic`: modes, set-points, ramps, interlocks, e-stop, program runner |

Units are in the names; times are integer nanoseconds of rig time.
"""

from tbm_rig_ros.plc.errors import PlcInputError
from tbm_rig_ros.plc.faults import Fault, FaultKind
from tbm_rig_ros.plc.limits import RigLimits
from tbm_rig_ros.plc.logic import Mode, PlcLogic, PlcSnapshot
from tbm_rig_ros.plc.probe import ProbeReading, ProbeWatch
from tbm_rig_ros.plc.program import Program, ProgramStep, parse_program, load_program

__all__ = ["Fault", "FaultKind", "PlcInputError", "RigLimits", "Mode", "PlcLogic", "PlcSnapshot", "ProbeReading",
           "ProbeWatch", "Program", "ProgramStep", "parse_program", "load_program"]
