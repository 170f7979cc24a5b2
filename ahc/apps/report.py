"""ahc-report: one report of the runs under a directory (a sweep, or one run).

    ahc-report runs/evaluate-multirun/<date_time>            # -> <dir>/report/report.md
    ahc-report runs/evaluate-multirun/<date_time> --out /tmp/report
"""

from __future__ import annotations

import argparse

from ahc.reporting.report import build_report


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="ahc-report", description=__doc__.splitlines()[0])
    parser.add_argument("root", help="directory holding runs (each with a metrics.csv)")
    parser.add_argument("--out", default=None, help="output directory (default: <root>/report)")
    args = parser.parse_args(argv)
    try:
        path = build_report(args.root, args.out)
    except FileNotFoundError as err:
        parser.exit(2, f"{err}\n")
    print(f"report: {path}")


if __name__ == "__main__":
    main()
