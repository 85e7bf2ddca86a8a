#!/usr/bin/env python3
"""Per-folder line and branch coverage from gcovr's JSON summary (tests/coverage/run_coverage.sh).

Adds up gcovr's per-file counts (lines covered / total, branches covered / total) for control/,
hal/can/, the rest of hal/ (core, linux, sim, each also alone) and firmware/, prints a table and
the weakest files of each folder, and exits 1 unless every folder with a threshold (control/,
hal/can/) reaches --min-lines % of its lines and --min-branches % of its branches.
"""
import argparse
import json
import sys

# (label, predicate on the file name relative to the repository, thresholds apply, indent)
GROUPS = [
    ("control/", lambda f: f.startswith("control/"), True, 0),
    ("hal/can/", lambda f: f.startswith("hal/can/"), True, 0),
    ("hal/ other than can/", lambda f: f.startswith("hal/") and not f.startswith("hal/can/"), False, 0),
    ("hal/core/", lambda f: f.startswith("hal/core/"), False, 2),
    ("hal/linux/", lambda f: f.startswith("hal/linux/"), False, 2),
    ("hal/sim/", lambda f: f.startswith("hal/sim/"), False, 2),
    ("firmware/", lambda f: f.startswith("firmware/"), False, 0),
]
WEAKEST = 4  # files listed per top folder


def percent(covered, total):
    return 100.0 * covered / total if total else float("nan")


def fmt(covered, total):
    if total == 0:
        return f"{'n/a':>7} {'0/0':>11}"
    return f"{percent(covered, total):6.1f}% {f'{covered}/{total}':>11}"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("summary", help="gcovr --json-summary output")
    parser.add_argument("--min-lines", type=float, default=90.0)
    parser.add_argument("--min-branches", type=float, default=75.0)
    parser.add_argument("--text", help="also write the table to this file")
    args = parser.parse_args()

    with open(args.summary, encoding="utf-8") as fh:
        files = json.load(fh)["files"]
    files = [dict(f, filename=f["filename"].replace("\\", "/").lstrip("./")) for f in files]

    rows, failures, weak = [], [], []
    header = f"{'folder':<24} {'lines':>19}   {'branches':>19}   files"
    rows.append(header)
    rows.append("-" * len(header))
    for label, pred, enforced, indent in GROUPS:
        mine = [f for f in files if pred(f["filename"])]
        lc = sum(f["line_covered"] for f in mine)
        lt = sum(f["line_total"] for f in mine)
        bc = sum(f["branch_covered"] for f in mine)
        bt = sum(f["branch_total"] for f in mine)
        mark = ""
        if enforced:
            ok_lines = lt > 0 and lc * 100.0 >= args.min_lines * lt
            ok_branches = bt > 0 and bc * 100.0 >= args.min_branches * bt
            mark = "  ok" if ok_lines and ok_branches else "  BELOW"
            if not ok_lines:
                failures.append(f"{label} lines {fmt(lc, lt).split()[0]} < {args.min_lines:g} %")
            if not ok_branches:
                failures.append(f"{label} branches {fmt(bc, bt).split()[0]} < {args.min_branches:g} %")
        rows.append(f"{' ' * indent + label:<24} {fmt(lc, lt)}   {fmt(bc, bt)}   {len(mine):>5}{mark}")
        if indent == 0 and mine:
            by_missed = sorted(mine, key=lambda f: (-(f["line_total"] - f["line_covered"]),
                                                     -(f["branch_total"] - f["branch_covered"])))
            weak.append((label, by_missed[:WEAKEST]))

    rows.append("")
    rows.append(f"thresholds for control/ and hal/can/: lines >= {args.min_lines:g} %, "
                f"branches >= {args.min_branches:g} %")
    rows.append("")
    rows.append("files with the most lines not covered, per folder (lines, branches):")
    for label, mine in weak:
        rows.append(f"  {label}")
        for f in mine:
            missed = f["line_total"] - f["line_covered"]
            rows.append(f"    {f['filename']:<44} {fmt(f['line_covered'], f['line_total'])} "
                        f"({missed} missed)   {fmt(f['branch_covered'], f['branch_total'])}")
    text = "\n".join(rows) + "\n"
    sys.stdout.write(text)
    if args.text:
        with open(args.text, "w", encoding="utf-8") as fh:
            fh.write(text)
    if failures:
        for f in failures:
            print(f"coverage_summary: below the threshold: {f}", file=sys.stderr)
        return 1
    print("coverage_summary: control/ and hal/can/ reach the thresholds")
    return 0


if __name__ == "__main__":
    sys.exit(main())
