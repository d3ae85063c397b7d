"""The single-bag comparison as text (printed) and CSV (written)."""

from __future__ import annotations

from pathlib import Path

from tbm_rig_ros.analysis.compare import Analysis
from tbm_rig_ros.analysis.fault_records import reaction_lines
from tbm_rig_ros.analysis.table import Column, fmt, text_table, write_csv

ROW_COLUMNS = (Column("quantity", 58), Column("unit", 5), Column("measured", 10, ">"), Column("model", 10, ">"),
               Column("diff", 10, ">"), Column("diff %", 7, ">"))
TOPIC_COLUMNS = (Column("topic", 40), Column("type", 34), Column("count", 7, ">"), Column("gaps", 5, ">"))
CSV_HEADERS = ("quantity", "unit", "measured", "model", "difference", "difference_pct")


def analysis_text(analysis: Analysis) -> str:
    op = analysis.operating_point
    start, end = analysis.window_ns
    lines = [f"bag: {analysis.run.path}",
             f"operating point (hold window {start / 1e9:.1f}–{end / 1e9:.1f} s rig time): "
             f"{op.radial_load_n:.0f} N, {op.speed_rpm:.1f} rpm, {op.interference_um:.1f} µm",
             f"model: RigModel ({analysis.run.custom_data.get('model_profile', 'physical')} profile) replay of "
             "the recorded PLC history (seed differs from the run); acceleration in the DH5980 band",
             *analysis.findings,
             *([f"incomplete bag: {analysis.run.stopped.describe()}"] if analysis.run.stopped else []),
             *fault_lines(analysis.run),
             "",
             text_table(ROW_COLUMNS, [[r.quantity, r.unit, fmt(r.measured), fmt(r.model), fmt(r.difference, 3),
                                       fmt(r.difference_pct, 3)] for r in analysis.rows])]
    lines += ["", *_steady_lines(analysis), "",
              text_table(TOPIC_COLUMNS, [[s.topic, s.type_name, str(s.count), str(s.sequence_gaps)]
                                         for s in analysis.run.stats.values()])]
    return "\n".join(lines)


def _steady_lines(analysis: Analysis) -> list[str]:
    st = analysis.steady
    snap = st.snapshot
    return ["model steady state at this operating point (a run reaches it only after ~25 min "
            "at constant load):",
            f"  roller {snap.roller_temperature_c:.2f} °C, cone {snap.cone_temperature_c:.2f} °C, "
            f"cup {snap.cup_temperature_c:.2f} °C, body {snap.body_temperature_c:.2f} °C; "
            f"95 % of the rise after {st.roller_time_to_95_percent_s / 60:.1f} min (roller), "
            f"{st.body_time_to_95_percent_s / 60:.1f} min (body)",
            f"  fit pressure {snap.fit_pressure_mpa:.1f} MPa, hoop stress {snap.hoop_stress_mpa:.0f} MPa, "
            f"clearance {snap.clearance_um:.2f} µm, radial stiffness {snap.radial_stiffness_n_per_m:.3e} N/m "
            f"per bearing, {snap.loaded_rollers} loaded rollers"]


def fault_lines(run) -> list[str]:
    """The fault section of a run with rehearsed faults (`analysis.fault_records`), else none."""
    if not run.faults or run.plc is None:
        return []
    return reaction_lines(run.faults, run.plc.stamps_ns, run.plc.values["mode"], run.custom_data)


def write_analysis(analysis: Analysis, out_dir: Path) -> list[Path]:
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    text_path = out_dir / "analysis.txt"
    text_path.write_text(analysis_text(analysis) + "\n", encoding="utf-8")
    csv_path = write_csv(out_dir / "analysis.csv", CSV_HEADERS,
                         [[r.quantity, r.unit, r.measured, r.model, r.difference, r.difference_pct]
                          for r in analysis.rows])
    return [text_path, csv_path]
