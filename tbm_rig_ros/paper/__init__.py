"""The paper's reproduction: its published numbers beside the model's and the rig's.

Builds on `tbm_rig_ros.analysis` and `tbm_rig_ros.model`; neither imports this package.
Submodules import each other directly, never this `__init__`.

| module             | responsibility                                                           |
|--------------------|--------------------------------------------------------------------------|
| `published`        | every number the paper prints, each with its figure or section           |
| `profile_fit`      | the fits of the model's `paper` profile (`model.paper_profile`) on those numbers |
| `fig7_curve`       | the paper's Fig. 7 as an empirical curve (not physics), for comparison   |
| `errors`           | `PaperError` (an `AnalysisError`)                                        |
| `rows`             | `PaperRow`: measured, model, paper, errors the paper's way and the usual way |
| `temperature`, `vibration`, `speed_sweep` | Figs 9/10/15/16, 13/17, 12 from bags              |
| `report`, `report_files` | `build_paper_report`: several bags (read on both cores) → CSV, PNG, one self-contained HTML |
| `hold_results`     | one hold's peak, RMS, orders and figure material within the memory budget (long holds streamed) |
| `replays`          | the report's model replays in worker processes (long ones reduced to per-hold results) |
| `verdicts`         | the paper's claims and the written rules that judge each from the rows    |
| `model_figures`, `model_table` | `tbm-rig model`: Section 2.1, Figs 5–7, 9–11 from the model alone |
| `dynamics_figures`, `dynamics_table` | `tbm-rig dynamics`: Figs 12 and 13 from the model alone |
| `dynamics_stats`   | peak, RMS and 1X-5X over chipping seeds (mean ± sd), tones by the coherent mean |
| `dynamics_grid`    | `tbm-rig dynamics --json`: per speed and interference                    |
| `model_dynamics`   | the paper report's section of the model's own Figs 12/13                 |
| `model_sections`   | the report's model-only parts (model dynamics, the sweep's deterministic rows), cached |
| `result_cache`, `section_json` | the user's cache of model-only results (key: parameters, code, version); rows and figures as JSON |
| `plots`            | PNG figures and their CSV (matplotlib imported only when drawing)        |
"""
