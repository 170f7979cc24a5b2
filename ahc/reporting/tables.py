"""Gather the runs of a sweep into one tidy table and pivot it into the paper's Table 3."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

SEAS = ("slight", "moderate", "rough", "very_rough")
#: The paper's Table 3 [%]: heave compensation of its RL (DDPG) and PD controllers.
PAPER_TABLE3 = pd.DataFrame(
    {"slight": [96.9, 86.6], "moderate": [99.3, 89.8], "rough": [98.1, 92.1], "very_rough": [95.53, 83.26]},
    index=pd.Index(["ddpg", "pd"], name="controller"),
)


def gather(root: str | Path) -> pd.DataFrame:
    """Every ``metrics.csv`` under ``root`` (a run or a sweep directory) as one table, with the
    columns ``run`` (the run directory relative to root) and ``source`` (``training``: the final
    evaluation of an ahc-train run, beside its learning_curve.csv; else ``evaluation``). Raises if
    there is none."""
    root = Path(root)
    if not root.is_dir():
        raise FileNotFoundError(f"ahc-report: no directory {root}")
    paths = sorted(p for p in root.rglob("metrics.csv") if "checkpoints" not in p.parts)
    if not paths:
        raise FileNotFoundError(f"ahc-report: no metrics.csv under {root}")
    tables = []
    for path in paths:
        table = pd.read_csv(path)
        table.insert(0, "run", path.parent.relative_to(root).as_posix() or ".")
        table.insert(1, "source", "training" if (path.parent / "learning_curve.csv").is_file() else "evaluation")
        tables.append(table)
    return pd.concat(tables, ignore_index=True)


def table3(results: pd.DataFrame, scenario: str = "compensation") -> pd.DataFrame:
    """Compensation % per controller (rows) and sea state (columns) in ``scenario``: mean, std over
    seeds and runs, and n; from the evaluation runs when there are any (a training run's own final
    evaluation uses other histories). With ``oracle_pct`` in the runs, a row ``oracle``: the optimal
    bound on the same histories (one value per sea state and seed)."""
    rows = results[results["scenario"] == scenario]
    if (rows["source"] == "evaluation").any():
        rows = rows[rows["source"] == "evaluation"]
    stats = rows.groupby(["controller", "sea_state"])["compensation_pct"].agg(["mean", "std", "count"])
    if "oracle_pct" in rows and rows["oracle_pct"].notna().any():
        bound = rows.dropna(subset=["oracle_pct"]).groupby(["sea_state", "seed"])["oracle_pct"].mean()
        bound = bound.groupby("sea_state").agg(["mean", "std", "count"])
        bound.index = pd.MultiIndex.from_product([["oracle"], bound.index], names=["controller", "sea_state"])
        stats = pd.concat([stats, bound])
    out = stats.unstack("sea_state")
    seas = [s for s in SEAS if s in out["mean"].columns] + [s for s in out["mean"].columns if s not in SEAS]
    return out.reindex(columns=seas, level=1)


def format_table3(stats: pd.DataFrame, with_paper: bool = True) -> pd.DataFrame:
    """'mean +- std (n)' cells; with_paper: rows with the paper's Table 3 value and our difference
    for the paper's controllers (pd, ddpg)."""
    mean, std, n = stats["mean"], stats["std"], stats["count"]
    cells = mean.map("{:.2f}".format) + np.where(n > 1, " +- " + std.map("{:.2f}".format), "") + " (" + n.astype(
        "Int64").astype(str) + ")"
    out = cells.where(mean.notna(), "")
    for controller in list(out.index) if with_paper else []:
        if controller in PAPER_TABLE3.index:
            paper = PAPER_TABLE3.loc[controller].reindex(out.columns)
            out.loc[f"{controller}: paper"] = paper.map(lambda v: "" if pd.isna(v) else f"{v:.2f}")
            diff = mean.loc[controller] - paper
            out.loc[f"{controller}: ours - paper"] = diff.map(lambda v: "" if pd.isna(v) else f"{v:+.2f}")
    return out
