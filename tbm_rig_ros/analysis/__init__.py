"""Tools over recorded rig bags — pure: numpy, scipy and the bag reader; never rclpy.

The paper's reproduction (its figures, its numbers) is `tbm_rig_ros.paper`, which builds on this
package; nothing here imports it. Submodules import each other directly, never this `__init__`.

| module     | responsibility                                                         |
|------------|------------------------------------------------------------------------|
| `errors`   | `AnalysisError`                                                        |
| `checks`   | argument checks shared by the pure functions                          |
| `recorded` | bag → `RecordedRun` (numpy series per topic, counts, sequence gaps)     |
| `holds`    | every hold of a PLC history (thrust and speed at non-zero set-points)  |
| `replay`   | the recorded PLC history through `RigModel`, with variants (no interference, no thermal fit change) |
| `hold_signals` | one hold's acceleration, measured and model, filtered alike; order bases (`OrderBase`) |
| `spectra`  | amplitude spectra, order amplitudes 1X…5X, peak, RMS, the paper's median-average filter |
| `nonlinear`| phase trajectory, Poincaré sections, motion class, Lyapunov (Benettin, Rosenstein) |
| `compare`  | measured vs model rows for the bag's longest hold (`tbm-rig analyse BAG`) |
| `recorded_model` | whether the replay's model is the one the bag records (its model hash) |
| `calibrate`| the thermal network fitted to a probe history (`tbm-rig calibrate thermal`) |
| `modal`    | output-only modal identification, FDD/EFDD (`tbm-rig calibrate modal`)  |
| `report`   | that comparison as text and CSV                                        |
| `table`    | the plain-text and CSV table writer every table goes through           |
| `workers`  | the package's one way to run work in other processes (`WorkerPool`, spawn) |
"""

from tbm_rig_ros.analysis.compare import Analysis, Row, analyse_bag, analyse_run
from tbm_rig_ros.analysis.errors import AnalysisError
from tbm_rig_ros.analysis.recorded import RecordedRun, load_run
from tbm_rig_ros.analysis.report import analysis_text, write_analysis

__all__ = ["Analysis", "Row", "analyse_bag", "analyse_run", "analysis_text", "AnalysisError", "RecordedRun",
           "load_run", "write_analysis"]
