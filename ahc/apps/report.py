"""ahc-report: one report of the runs under a directory (a sweep, or one run).

    ahc-report runs/evaluate-multirun/<date_time>            # -> <dir>/report/report.md
    ahc-report runs/evaluate-multirun/<date_time> --out /tmp/report
    ahc-report runs/evaluate-multirun/<date_time> --logger mlflow --logger-option tracking_uri=file:$PWD/mlruns
"""

from __future__ import annotations

import argparse
from pathlib import Path

import pandas as pd

from ahc.reporting.report import build_report
from ahc.reporting.tables import table3
from ahc.tracking import LOGGER_KINDS, build_logger_config, log_once, logger_preset


def headline_scalars(results: pd.DataFrame) -> dict[str, float]:
    """The report's Table 3 means, one scalar per case, controller and sea state:
    ``compensation/pd/moderate`` [%] (the ``oracle`` row: the bound)."""
    scalars = {}
    for scenario in results["scenario"].drop_duplicates():
        mean = table3(results, scenario)["mean"]
        for controller, row in mean.iterrows():
            scalars.update({f"{scenario}/{controller}/{sea}": float(v) for sea, v in row.items() if pd.notna(v)})
    return scalars


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="ahc-report", description=__doc__.splitlines()[0])
    parser.add_argument("root", help="directory holding runs (each with a metrics.csv)")
    parser.add_argument("--out", default=None, help="output directory (default: <root>/report)")
    parser.add_argument("--logger", choices=LOGGER_KINDS, default="none",
                        help="also log the headline table (Table 3's means) to this tracker (docs/tracking.md), "
                             "its files under the output directory")
    parser.add_argument("--logger-option", action="append", default=[], metavar="KEY=VALUE",
                        help="a key of conf/logger/<kind>.yaml, e.g. tracking_uri=file:/tmp/mlruns (repeatable)")
    args = parser.parse_args(argv)
    try:
        tracking = build_logger_config(logger_preset(args.logger, args.logger_option))
    except ValueError as err:
        parser.error(str(err))
    try:
        path = build_report(args.root, args.out)
    except FileNotFoundError as err:
        parser.exit(2, f"{err}\n")
    if tracking.kind != "none":
        results = pd.read_csv(path.parent / "results.csv")
        root = Path(args.root).resolve()
        log_once(tracking, path.parent, headline_scalars(results), "ahc-report", hparams={"root": str(root)},
                 name=root.name)
        print(f"logged the headline table to {tracking.kind} under {path.parent}")
    print(f"report: {path}")


if __name__ == "__main__":
    main()
