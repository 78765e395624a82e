#!/usr/bin/python3
"""mc_cdf.py EVAL_DIR: the Monte Carlo CDF plot of ./nr5g eval, as PNG.

Reads EVAL_DIR/cdf.csv (estimate,quantile,error_m; nearest-rank quantiles of
the horizontal error pooled over every drop, written by nr5g_mc_report) and
EVAL_DIR/summary.json (scenario, profile, seed set, health), writes
EVAL_DIR/plots/cdf.png: one curve per estimate, the 3GPP Rel-17 horizontal
targets at the 90th percentile (1 m commercial, 0.2 m IIoT) marked. Uses
matplotlib's Agg backend only (Debian python3-matplotlib).
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLOURS = {"ue_fix": "tab:green", "ue_pose": "tab:blue", "localization": "tab:red",
           "localization_smoothed": "tab:orange", "rssi_pose": "c"}


def main(argv):
    if len(argv) != 2:
        print("usage: mc_cdf.py EVAL_DIR", file=sys.stderr)
        return 2
    d = argv[1]
    with open(os.path.join(d, "summary.json")) as f:
        summary = json.load(f)
    curves = {}
    with open(os.path.join(d, "cdf.csv")) as f:
        for row in csv.DictReader(f):
            q, e = float(row["quantile"]), float(row["error_m"])
            curves.setdefault(row["estimate"], ([], []))
            curves[row["estimate"]][0].append(e)
            curves[row["estimate"]][1].append(q)
    if not curves:
        print(f"mc_cdf: {d}/cdf.csv has no estimate", file=sys.stderr)
        return 1
    fig, ax = plt.subplots(figsize=(8, 5.5))
    for name, (e, q) in curves.items():
        ax.step([max(x, 1e-6) for x in e], q, where="post", color=COLOURS.get(name), label=name)
    for x, label in ((1.0, "Rel-17 commercial, 1 m"), (0.2, "Rel-17 IIoT, 0.2 m")):
        ax.axvline(x, color="grey", ls="--", lw=0.8)
        ax.text(x, 0.02, " " + label, rotation=90, fontsize=7, color="grey", va="bottom")
    ax.axhline(0.9, color="k", ls=":", lw=0.8)
    ax.set_xscale("log")
    ax.set_xlabel("horizontal error |e_xy|, m (log)")
    ax.set_ylabel("fraction of samples, all drops pooled")
    ax.set_ylim(0, 1.01)
    ax.grid(True, which="both", alpha=0.3)
    title = (f"{summary['scenario']} / {summary['profile']}: {len(summary['seeds'])} drops, "
             f"{summary['seed_set']} seeds")
    if summary["seed_set"] != "evaluation":
        title += " (TUNING: not an evaluation)"
    if not summary["ok"]:
        title += " - FAILED drops, see report.md"
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=8, loc="lower right")
    os.makedirs(os.path.join(d, "plots"), exist_ok=True)
    out = os.path.join(d, "plots", "cdf.png")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
