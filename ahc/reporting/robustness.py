"""The robustness study's table: every controller on every perturbation, and each one's worst case.

A run of the study records its perturbation (metrics.csv ``perturbation``) and the plant and delays it ran
(``payload_kg``, ``K_oil_pa``, ...). A perturbation's axis is the one of `AXES` whose value differs from
the ``nominal`` runs'; the nominal point lies on every axis.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ahc.reporting.tables import SEAS

#: metrics.csv column -> (axis label, factor to its plotted unit)
AXES = {
    "payload_kg": ("payload [t]", 1e-3),
    "K_oil_pa": ("oil bulk modulus [GPa]", 1e-9),
    "T_w_s": ("swash time constant T_w [s]", 1.0),
    "leakage_m3_s_pa": ("leakage k_1p + k_1m [m^3/(s Pa)]", 1.0),
    "sensor_latency_s": ("sensor latency [s]", 1.0),
    "actuator_latency_s": ("actuator latency [s]", 1.0),
    "sensor_scale": ("sensor scale [-]", 1.0),
}


def is_study(results: pd.DataFrame) -> bool:
    """Whether the runs hold a robustness study: several perturbations, one of them ``nominal``."""
    return "perturbation" in results and results["perturbation"].nunique() > 1 and \
        (results["perturbation"] == "nominal").any()


def axis_of(results: pd.DataFrame) -> dict[str, str]:
    """{perturbation: its axis (an `AXES` column)}: the column that differs from the nominal runs';
    ``several`` where more than one does, ``nominal`` for the reference point."""
    nominal = results[results["perturbation"] == "nominal"].iloc[0]
    out = {}
    for name, rows in results.groupby("perturbation"):
        if name == "nominal":
            out[name] = "nominal"
            continue
        row = rows.iloc[0]
        moved = [c for c in AXES if c in row and not np.isclose(row[c], nominal[c], rtol=1e-12, atol=0.0)]
        out[name] = moved[0] if len(moved) == 1 else "several"
    return out


def robustness_table(results: pd.DataFrame) -> pd.DataFrame:
    """Per controller, perturbation and sea state: mean compensation %, mean fraction_of_oracle, the bound
    oracle_pct and runs n, with the perturbation's ``axis`` and its ``value`` on it (SI units). The nominal
    rows appear once per axis, at the nominal value."""
    rows = results[results["perturbation"].notna() & (results["scenario"] == "compensation")]
    axis = axis_of(rows)
    keys = ["controller", "perturbation", "sea_state"]
    agg = {"compensation_pct": ("compensation_pct", "mean"), "n": ("compensation_pct", "count")}
    for column in ("fraction_of_oracle", "oracle_pct"):
        if column in rows:
            agg[column] = (column, "mean")
    table = rows.groupby(keys).agg(**agg).reset_index()
    first = rows.groupby("perturbation").first()
    parts = []
    for name, part in table.groupby("perturbation"):
        on = [a for a in AXES if a in set(axis.values())] if name == "nominal" else [axis[name]]
        for a in on or ["several"]:
            parts.append(part.assign(axis=a, value=first.loc[name, a] if a in AXES else np.nan))
    table = pd.concat(parts, ignore_index=True)
    table = table[["controller", "perturbation", "axis", "value", *[c for c in table if c not in
                                                                     ("controller", "perturbation", "axis", "value")]]]
    order = {s: i for i, s in enumerate(SEAS)}
    table["_sea"] = table["sea_state"].map(lambda s: order.get(s, len(order)))
    table = table.sort_values(["axis", "value", "perturbation", "_sea", "controller"])
    return table.drop(columns="_sea").reset_index(drop=True)


def format_robustness(table: pd.DataFrame) -> pd.DataFrame:
    """Perturbations (rows) x controllers: 'mean compensation % over the seas (lowest fraction of the
    bound)', and a last row with each controller's worst fraction over the whole grid."""
    has_f = "fraction_of_oracle" in table
    table = table.drop_duplicates(["controller", "perturbation", "sea_state"])  # nominal: once, not per axis
    by = table.groupby(["perturbation", "controller"])
    mean = by["compensation_pct"].mean().unstack()
    cells = mean.map("{:.2f}".format)
    if has_f:
        low = by["fraction_of_oracle"].min().unstack()
        cells = cells + low.map(lambda f: "" if pd.isna(f) else f" ({f:.3f})")
    order = table.drop_duplicates("perturbation")["perturbation"]
    cells = cells.reindex([p for p in order if p in cells.index])
    if has_f:
        worst = table.groupby("controller")["fraction_of_oracle"].min()
        cells.loc["worst fraction"] = worst.reindex(cells.columns).map("{:.3f}".format)
    cells.index.name = "perturbation"
    cells.columns.name = None
    return cells
