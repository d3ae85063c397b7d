"""Analysis of recorded rig bags — pure: numpy, scipy and the bag reader; never rclpy.

| module     | responsibility                                                         |
|------------|------------------------------------------------------------------------|
| `errors`   | `AnalysisError`                                                        |
| `checks`   | argument checks shared by the pure functions                          |
| `recorded` | bag → `RecordedRun` (numpy series per topic, counts, sequence gaps)     |
| `signals`  | hold windows of a recorded run                                         |
| `spectra`  | amplitude spectra, order amplitudes 1X…5X, peak, RMS, the paper's median-average filter |
| `nonlinear`| phase trajectory, Poincaré sections, motion class, Lyapunov (Benettin, Rosenstein) |
| `paper_model`, `model_table` | `tbm-rig model`: model vs the paper's Section 2.1, Figs 5–7, 9–11 |
| `plots`    | PNG figures and their CSV (matplotlib imported only when drawing)      |
| `compare`  | measured vs model rows for the recorded operating point                |
| `report`   | the table as text and CSV                                              |
| `holds`    | every hold of a PLC history (thrust and speed at non-zero set-points)  |
| `replay`   | the recorded PLC history through `RigModel`, with variants (no interference, no thermal fit change) |
| `hold_signals` | one hold's acceleration, measured and model, filtered alike; order bases (`OrderBase`) |
| `paper_rows` | `PaperRow`: measured, model, paper, errors the paper's way and the usual way |
| `paper_thermal_test`, `paper_vibration_test`, `paper_stability_test` | Figs 9/10/15/16, 13/17, 12 from bags |
| `paper_report`, `paper_report_files` | `build_paper_report`: several bags → CSV, PNG, one self-contained HTML |
"""

from tbm_rig_ros.analysis.compare import Analysis, Row, analyse_bag, analyse_run
from tbm_rig_ros.analysis.errors import AnalysisError
from tbm_rig_ros.analysis.recorded import RecordedRun, load_run
from tbm_rig_ros.analysis.report import write_analysis

__all__ = ["Analysis", "Row", "analyse_bag", "analyse_run", "AnalysisError", "RecordedRun",
           "load_run", "write_analysis"]
