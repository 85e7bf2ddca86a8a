#!/usr/bin/env python3
"""MSSE against GNSS noise (docs/sensing.md): case 1 with the rtk profile, its GNSS position
noise replaced by white noise of sigma per axis (0.01 to 2 m, no wander), the estimator's
failsafe limit out of the way. Writes sensing_curve.csv and, with matplotlib, sensing_curve.png.

usage: sensing_curve.py USV_SIM OUT_DIR [--case N] [--seed S]
"""
import csv
import json
import os
import subprocess
import sys

SIGMAS_M = [0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0]


def main(argv):
    if len(argv) < 3 or argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if len(argv) > 1 and argv[1] in ("-h", "--help") else 2
    usv_sim, out_dir = argv[1], argv[2]
    case, seed = "1", "1"
    rest = argv[3:]
    while rest:
        if rest[0] == "--case" and len(rest) > 1:
            case = rest[1]
        elif rest[0] == "--seed" and len(rest) > 1:
            seed = rest[1]
        else:
            print(f"sensing_curve.py: unknown option {rest[0]!r}", file=sys.stderr)
            return 2
        rest = rest[2:]
    os.makedirs(out_dir, exist_ok=True)
    rows = []
    for sigma in SIGMAS_M:
        profile = os.path.join(out_dir, f"gnss_{sigma:g}.sensors")
        with open(profile, "w") as f:
            f.write("base = rtk\n")
            f.write(f"gnss_position.sigma_m = {sigma:g}\n")
            f.write("gnss_position.wander_sigma_m = 0\n")
            f.write("estimator.position_sigma_limit_m = 100\n")
        run_dir = os.path.join(out_dir, f"gnss_{sigma:g}")
        subprocess.run([usv_sim, "run", "--case", case, "--method", "nmpc", "--sensors", profile,
                        "--sensor-seed", seed, "--out", run_dir, "--quiet"], check=False)
        with open(os.path.join(run_dir, "metrics.json")) as f:
            m = json.load(f)
        row = {"gnss_sigma_m": sigma}
        for v in m["vessels"]:
            row[v["name"] + "_msse_m"] = v["msse_m"]
            row[v["name"] + "_converged"] = v["converged"]
            row[v["name"] + "_position_rms_m"] = (
                m["estimation"][v["name"]]["rms_error"]["x_m"] ** 2 +
                m["estimation"][v["name"]]["rms_error"]["y_m"] ** 2) ** 0.5
        rows.append(row)
    path = os.path.join(out_dir, "sensing_curve.csv")
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    print(f"wrote {path}")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib not available: no figure (run with /usr/bin/python3)")
        return 0
    fig, ax = plt.subplots(figsize=(6, 4))
    for name in ("leader", "follower1", "follower2"):
        ax.loglog([r["gnss_sigma_m"] for r in rows], [r[name + "_msse_m"] for r in rows], "o-", label=name)
    ax.loglog(SIGMAS_M, SIGMAS_M, "k:", label="sigma")
    ax.set_xlabel("GNSS position noise, 1 sigma per axis (m)")
    ax.set_ylabel("MSSE (m)")
    ax.set_title(f"case {case}, rtk sensors otherwise, seed {seed}")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    png = os.path.join(out_dir, "sensing_curve.png")
    fig.savefig(png, dpi=110)
    print(f"wrote {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
