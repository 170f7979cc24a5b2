"""``ahc-report``: gather a sweep's runs into results.csv/.parquet, Table 3 beside the paper's, figures
and a markdown page (``<out>/report.md``)."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pandas as pd

from ahc.evaluation.traces import read_traces
from ahc.reporting import figures
from ahc.reporting.robustness import format_robustness, is_study, robustness_table
from ahc.reporting.tables import SEAS, format_suite, format_table3, gather, headings, suite_table, table3
from ahc.runinfo import atomic_write_bytes, atomic_write_csv


def _markdown(table: pd.DataFrame) -> str:
    """A pipe table of a DataFrame (index as the first column)."""
    head = [table.index.name or "", *map(str, table.columns)]
    lines = ["| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
    for index, row in table.iterrows():
        lines.append("| " + " | ".join([str(index), *map(str, row.to_numpy())]) + " |")
    return "\n".join(lines)


def _psd_tables(root: Path) -> pd.DataFrame | None:
    """Every psd.csv under root, with its ``run`` (as `gather`'s)."""
    paths = sorted(root.rglob("psd.csv"))
    tables = [pd.read_csv(p).assign(run=p.parent.relative_to(root).as_posix() or ".") for p in paths]
    return pd.concat(tables, ignore_index=True) if tables else None


def build_report(root: str | Path, out: str | Path | None = None) -> Path:
    """Write the report of the runs under ``root`` into ``out`` (default ``root/report``)."""
    root = Path(root)
    out = Path(out) if out is not None else root / "report"
    results = gather(root)
    atomic_write_csv(out / "results.csv", results)
    buffer = io.BytesIO()
    results.to_parquet(buffer, index=False)
    atomic_write_bytes(out / "results.parquet", buffer.getvalue())
    md = [f"# ahc report: `{root}`", "", f"{len(results)} rows from {results['run'].nunique()} runs "
          "(`results.csv`, `results.parquet`). Heave compensation %: mean +- std over seeds (n).", ""]
    psd = _psd_tables(root)
    if is_study(results):  # the robustness study: every perturbation in one table; the rest on the nominal plant
        table = robustness_table(results)
        atomic_write_csv(out / "table_robustness.csv", table)
        fig = figures.robustness_figure(table, out / "figures" / "robustness.png")
        md += ["## Robustness: the plant and the delays", "",
               "Compensation % averaged over the seas (the lowest fraction of the bound among them), the bound "
               "solved on each perturbed plant; `worst fraction`: the controller's lowest over the grid "
               "(`table_robustness.csv` has every sea).", "",
               _markdown(format_robustness(table)), "", f"![robustness](figures/{fig.name})", ""]
        nominal = results["perturbation"].isna() | (results["perturbation"] == "nominal")
        results = results[nominal]
        psd = None if psd is None else psd[psd["run"].isin(set(results["run"]))]
        md += ["The tables below are on the nominal plant.", ""]
    heads = headings(results)
    if len(heads) > 1:  # the rope-limit suite: every heading in one table; the per-case tables at the paper's
        table = suite_table(results)
        atomic_write_csv(out / "table_suite.csv", table)
        fig = figures.suite_figure(table, out / "figures" / "suite.png")
        md += ["## Every controller at every heading", "",
               "Compensation % (fraction of the optimal bound on the same histories), mean over seeds; "
               "`worst fraction`: the controller's lowest fraction of the bound (`table_suite.csv`).", "",
               _markdown(format_suite(table)), "", f"![suite](figures/{fig.name})", ""]
        paper = 135.0 if 135.0 in heads else heads[0]
        results = results[results["heading_deg"].isna() | (results["heading_deg"] == paper)]
        psd = None if psd is None or "heading_deg" not in psd else psd[psd["heading_deg"] == paper]
        md += [f"The tables below are at the heading {paper:g} deg.", ""]
    for scenario in [s for s in ("compensation", "offset_tracking", "disturbance_rejection", "noise_low",
                                 "noise_high") if s in set(results["scenario"])]:
        stats = table3(results, scenario)
        cells = format_table3(stats, with_paper=scenario == "compensation")
        atomic_write_csv(out / f"table_{scenario}.csv", cells.reset_index())
        md += [f"## {scenario}", "", _markdown(cells), ""]
        bars = figures.compensation_bars(stats, out / "figures" / f"compensation_{scenario}.png", scenario)
        md += [f"![compensation, {scenario}](figures/{bars.name})", ""]
        if psd is not None and scenario in set(psd["scenario"]):
            fig = figures.psd_figure(psd[psd["scenario"] == scenario], out / "figures" / f"psd_{scenario}.png",
                                     f"PSD of the compensated motion, {scenario}")
            md += [f"![PSD, {scenario}](figures/{fig.name})", ""]
        if "tracking_rms_m" in results and scenario == "offset_tracking":
            rows = results[results["scenario"] == scenario]
            tracking = rows.groupby(["controller", "sea_state"])["tracking_rms_m"].mean().unstack() * 1000
            tracking = tracking[[s for s in SEAS if s in tracking.columns]]
            md += ["Offset tracking, RMS of c - r over the offset window [mm]:", "",
                   _markdown(tracking.round(1)), ""]
    traces = sorted(root.rglob("traces.rrd"))
    for i, path in enumerate(traces[:4]):
        runs = read_traces(path)
        if i == 0:
            fig = figures.heave_figure(runs, out / "figures" / "net_heave.png")
            md += ["## Time histories", "", f"![net heave](figures/{fig.name})", ""]
        name = path.parent.relative_to(root).as_posix().replace("/", "_") or "run"
        offset = any(np.any(r.get("reference", 0.0)) for r in runs.values())
        title = f"{path.parent.name}: first 200 s (cf. the paper's Fig. {7 if offset else 8})"
        fig = figures.trace_figure(runs, out / "figures" / f"traces_{name}.png", title)
        md += [f"![traces {name}](figures/{fig.name})", ""]
    curves = {p.parent.relative_to(root).as_posix() or ".": pd.read_csv(p)
              for p in sorted(root.rglob("learning_curve.csv"))}
    curves = {k: v for k, v in curves.items() if len(v)}
    if curves:
        fig = figures.learning_figure(curves, out / "figures" / "learning_curves.png")
        md += ["## Learning curves", "", f"![learning curves](figures/{fig.name})", ""]
    path = out / "report.md"
    atomic_write_bytes(path, "\n".join(md).encode())
    return path
