"""Report figures (matplotlib, PNG): compensation per sea state, PSDs of the compensated motion,
time histories, learning curves."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from ahc.reporting.tables import SEAS  # noqa: E402
from ahc.runinfo import atomic_path  # noqa: E402


def _save(fig, path: Path) -> Path:
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, bbox_inches="tight", format="png")
    plt.close(fig)
    return path


def compensation_bars(stats: pd.DataFrame, path: Path, title: str) -> Path:
    """Grouped bars: compensation % (mean, std over seeds) per sea state and controller."""
    mean, std = stats["mean"], stats["std"].fillna(0.0)
    seas, controllers = list(mean.columns), list(mean.index)
    fig, ax = plt.subplots(figsize=(8, 3.6))
    width = 0.8 / max(len(controllers), 1)
    for i, c in enumerate(controllers):
        x = np.arange(len(seas)) + (i - (len(controllers) - 1) / 2) * width
        ax.bar(x, mean.loc[c], width, yerr=std.loc[c], label=c, capsize=2)
    ax.set_xticks(np.arange(len(seas)), seas)
    ax.set_ylabel("heave compensation [%]")
    low = float(np.nanmin(mean.to_numpy())) if mean.size else 0.0
    ax.set_ylim(max(0.0, low - 5), 100)
    ax.set_title(title)
    ax.legend(fontsize=8, ncol=3)
    ax.grid(axis="y", alpha=0.3)
    return _save(fig, path)


def psd_figure(psd: pd.DataFrame, path: Path, title: str) -> Path:
    """One panel per sea state: PSD [m^2 s/rad] of the compensated motion per controller (mean over
    seeds) and of the uncompensated heave, log scale, 0-3 rad/s."""
    seas = [s for s in SEAS if s in set(psd["sea_state"])] or sorted(set(psd["sea_state"]))
    fig, axes = plt.subplots(1, len(seas), figsize=(3.2 * len(seas), 3.0), squeeze=False)
    for ax, sea in zip(axes[0], seas):
        rows = psd[(psd["sea_state"] == sea) & (psd["omega_rad_s"] <= 3.0)]
        unc = rows.groupby("omega_rad_s")["psd_uncompensated"].mean()
        ax.semilogy(unc.index, unc.to_numpy(), "k", lw=1.2, label="uncompensated")
        top = float(unc.max()) if len(unc) else 1.0
        ax.set_ylim(top * 1e-9, top * 3)  # nine decades: the numerical floor below is not informative
        for controller, group in rows.groupby("controller"):
            comp = group.groupby("omega_rad_s")["psd_compensated"].mean()
            ax.semilogy(comp.index, comp.to_numpy(), lw=0.9, label=controller)
        ax.set_title(sea)
        ax.set_xlabel("omega [rad/s]")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("PSD [m^2 s/rad]")
    axes[0][-1].legend(fontsize=7)
    fig.suptitle(title, y=1.03)
    return _save(fig, path)


def heave_figure(run: dict[str, dict[str, np.ndarray]], path: Path, window_s: float = 1000.0) -> Path:
    """The net heave at the winch z_winch per sea state over the first window (the paper's Fig. 2)."""
    labels = list(run)
    fig, axes = plt.subplots(len(labels), 1, figsize=(9, 1.7 * len(labels)), squeeze=False, sharex=True)
    for ax, label in zip(axes[:, 0], labels):
        t = run[label]["__time__"]
        k = t <= window_s
        ax.plot(t[k], run[label]["z_winch"][k], "k", lw=0.6)
        ax.set_ylabel(f"{label.split('/')[0]}\n[m]", fontsize=8)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("t [s]")
    fig.suptitle("net heave at the winch z_winch (cf. the paper's Fig. 2)")
    return _save(fig, path)


def trace_figure(runs: dict[str, dict[str, np.ndarray]], path: Path, title: str, window_s: float = 200.0) -> Path:
    """Compensated motion vs uncompensated heave (and the reference, if any) over the first window."""
    labels = list(runs)
    fig, axes = plt.subplots(len(labels), 1, figsize=(9, 1.9 * len(labels)), squeeze=False, sharex=True)
    for ax, label in zip(axes[:, 0], labels):
        run = runs[label]
        t = run["__time__"]
        k = t <= window_s
        ax.plot(t[k], run["z_winch"][k], "k", lw=0.8, label="uncompensated z_winch")
        ax.plot(t[k], run["compensated"][k], lw=0.9, label="compensated")
        if "reference" in run and np.any(run["reference"]):
            ax.plot(t[k], run["reference"][k], "--", lw=0.8, label="reference")
        ax.set_ylabel(f"{label}\n[m]", fontsize=8)
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=7, ncol=3)
    axes[-1, 0].set_xlabel("t [s]")
    fig.suptitle(title)
    return _save(fig, path)


def learning_figure(curves: dict[str, pd.DataFrame], path: Path) -> Path:
    """Episode reward and its mean over the last 30 episodes (the paper's Fig. 6), one line per run."""
    fig, ax = plt.subplots(figsize=(7, 3.2))
    for name, curve in curves.items():
        ax.plot(curve["episode"], curve["reward"], lw=0.6, alpha=0.5)
        ax.plot(curve["episode"], curve["reward_mean30"], lw=1.4, label=f"{name} (mean of 30)")
    ax.set_xlabel("episode")
    ax.set_ylabel("episode reward")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    return _save(fig, path)


def suite_figure(table: pd.DataFrame, path: Path) -> Path:
    """One panel per heading: fraction of the bound (compensation % / oracle %) per sea state, one line
    per controller (`ahc.reporting.tables.suite_table`)."""
    rows = table[table["controller"] != "oracle"]
    heads = sorted(rows["heading_deg"].unique(), reverse=True)
    seas = [s for s in SEAS if s in set(rows["sea_state"])] + sorted(set(rows["sea_state"]) - set(SEAS))
    colour = {c: f"C{i % 10}" for i, c in enumerate(sorted(set(rows["controller"])))}  # one per controller
    fig, axes = plt.subplots(1, len(heads), figsize=(4.2 * len(heads), 3.4), squeeze=False, sharey=True)
    for ax, heading in zip(axes[0], heads):
        for controller, group in rows[rows["heading_deg"] == heading].groupby("controller"):
            f = group.set_index("sea_state")["fraction_of_oracle"].reindex(seas)
            ax.plot(np.arange(len(seas)), f.to_numpy(), marker="o", lw=1.2, color=colour[controller],
                    label=controller)
        ax.axhline(1.0, color="k", lw=0.8)
        ax.set_xticks(np.arange(len(seas)), seas, fontsize=8)
        ax.set_title(f"heading {heading:g} deg")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("fraction of the bound")
    handles = {h.get_label(): h for ax in axes[0] for h in ax.get_lines() if not h.get_label().startswith("_")}
    fig.subplots_adjust(right=0.84)
    fig.legend(handles.values(), handles.keys(), fontsize=7, loc="center left", bbox_to_anchor=(0.85, 0.5))
    fig.suptitle("compensation / optimal bound on the same histories", y=1.04)
    return _save(fig, path)


def robustness_figure(table: pd.DataFrame, path: Path) -> Path:
    """One panel per perturbed axis: compensation % (mean over the seas) against the axis's value, one line
    per controller (`ahc.reporting.robustness.robustness_table`)."""
    from ahc.reporting.robustness import AXES

    axes_used = [a for a in AXES if a in set(table["axis"])]
    names = sorted(set(table["controller"]))
    palette = plt.get_cmap("tab20" if len(names) > 10 else "tab10")  # one colour per controller
    colour = {c: palette(i % palette.N) for i, c in enumerate(names)}
    cols = min(3, max(1, len(axes_used)))
    rows_n = -(-max(1, len(axes_used)) // cols)
    fig, panels = plt.subplots(rows_n, cols, figsize=(4.2 * cols, 3.1 * rows_n), squeeze=False)
    for ax, axis in zip(panels.ravel(), axes_used):
        label, unit = AXES[axis]
        for controller, group in table[table["axis"] == axis].groupby("controller"):
            mean = group.groupby("value")["compensation_pct"].mean()
            ax.plot(mean.index * unit, mean.to_numpy(), marker="o", lw=1.2, color=colour[controller],
                    label=controller)
        if axis == "payload_kg":  # 0.25 to 10 t: factors, evenly spaced
            ax.set_xscale("log")
        ax.set_xlabel(label)
        ax.grid(alpha=0.3)
    for ax in panels.ravel()[len(axes_used):]:
        ax.set_visible(False)
    for row in panels:
        row[0].set_ylabel("compensation [%], mean of the seas")
    handles = {h.get_label(): h for ax in panels.ravel() for h in ax.get_lines()}
    fig.subplots_adjust(right=0.86, hspace=0.45)
    fig.legend(handles.values(), handles.keys(), fontsize=7, loc="center left", bbox_to_anchor=(0.87, 0.5))
    fig.suptitle("robustness: the plant and the delays, one at a time", y=1.0)
    return _save(fig, path)
