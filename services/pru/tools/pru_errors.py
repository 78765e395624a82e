#!/usr/bin/python3
"""The PRU's corrections against the emulator's truth (docs/radio.md, "The PRU").

Reads the batch runner's PRU files of one or more runs (each DIR holds
<scenario>/pru_corrections.csv and <scenario>/<profile>/pru_ue_ranges.csv,
written when the scenario deploys a PRU) and prints:

1. the corrections' error at the PRU, relative (the mean over the gNBs of
   each set removed: the corrections are defined up to a common term),
   against sync + Tx TEG alone and against what a UE at the surveyed point
   should remove (sync + Tx TEG + the announced gNB position's error along
   that line of sight), with the share inside 2 sigma;
2. the decorrelation with the robot-PRU distance: for every corrected UE
   range, correction - (what that UE should remove), relative over the
   epoch's corrected gNBs, RMS per distance bin, beside what the UE would
   carry without the PRU (the same truth, relative).

Usage: pru_errors.py DIR [DIR ...] [--scenario NAME] [--profile P] [--skip-s 10]
"""
import argparse
import glob
import os
import sys

import numpy as np


def read(path):
    with open(path) as f:
        head = f.readline().strip().split(",")
    d = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {k: d[:, i] for i, k in enumerate(head)}


def relative(stamp, values):
    """values minus their mean over the rows of the same stamp (>= 2 rows)."""
    out = np.full_like(values, np.nan)
    for t in np.unique(stamp):
        m = stamp == t
        if m.sum() >= 2:
            out[m] = values[m] - values[m].mean()
    return out


def stats(x):
    x = x[np.isfinite(x)]
    if x.size == 0:
        return "n 0"
    a = np.abs(x)
    return "n %6d  RMS %.3f  p50 %.3f  p90 %.3f m" % (x.size, np.sqrt(np.mean(x * x)), np.percentile(a, 50),
                                                   np.percentile(a, 90))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dirs", nargs="+")
    ap.add_argument("--scenario", default=None)
    ap.add_argument("--profile", default="default")
    ap.add_argument("--skip-s", type=float, default=10.0, help="the filters' convergence, left out")
    a = ap.parse_args()
    pc, ue = [], []
    for d in a.dirs:
        for f in glob.glob(os.path.join(d, "**", "pru_corrections.csv"), recursive=True):
            if a.scenario and os.path.basename(os.path.dirname(f)) != a.scenario:
                continue
            pc.append(read(f))
            u = os.path.join(os.path.dirname(f), a.profile, "pru_ue_ranges.csv")
            if os.path.exists(u):
                ue.append(read(u))
    if not pc:
        sys.exit("no pru_corrections.csv under " + " ".join(a.dirs))
    print("runs: %d (corrections), %d (UE ranges)" % (len(pc), len(ue)))
    skip = a.skip_s * 1e9
    e_st, e_sh, inside, nlos = [], [], [], []
    for k, r in enumerate(pc):
        m = r["stamp_ns"] >= skip
        st = r["stamp_ns"][m] + 1e13 * k  # runs apart
        e_st.append(relative(st, r["correction_m"][m] - r["truth_sync_tx_m"][m]))
        e = relative(st, r["correction_m"][m] - r["truth_shared_m"][m])
        e_sh.append(e)
        inside.append(np.abs(e) <= 2.0 * r["sigma_m"][m])
        nlos.append(r["pru_nlos"][m] > 0)
    e_st, e_sh, inside, nlos = map(np.concatenate, (e_st, e_sh, inside, nlos))
    print("1. corrections at the PRU (t >= %.0f s), relative error:" % a.skip_s)
    print("   vs sync + Tx TEG:            " + stats(e_st))
    print("   vs what a UE there removes:  " + stats(e_sh) + "  inside 2 sigma %.2f" % np.mean(inside[np.isfinite(e_sh)]))
    print("     of links LoS at the PRU:   " + stats(e_sh[~nlos]))
    print("     of links NLoS at the PRU:  " + stats(e_sh[nlos]))
    if not ue:
        return
    print("2. at the UE (corrected ranges; relative over the epoch's corrected gNBs), by robot-PRU distance:")
    print("   %-10s %-48s %-48s" % ("d (m)", "correction - truth", "without the PRU (truth)"))
    rows = []
    for k, r in enumerate(ue):
        m = (r["corrected"] > 0) & (r["stamp_ns"] >= skip)
        st = r["stamp_ns"][m] + 1e13 * k
        rows.append((r["d_pru_m"][m], relative(st, r["correction_m"][m] - r["truth_shared_m"][m]),
                     relative(st, r["truth_shared_m"][m]), r["nlos"][m] > 0))
    d, ec, e0, un = (np.concatenate([x[i] for x in rows]) for i in range(4))
    for lo, hi in [(0, 20), (20, 40), (40, 60), (60, 80), (80, 1e9)]:
        b = (d >= lo) & (d < hi)
        if b.sum() == 0:
            continue
        print("   %-10s %-48s %-48s" % ("%g-%g" % (lo, hi) if hi < 1e9 else ">%g" % lo, stats(ec[b]), stats(e0[b])))
    print("   all        %-48s %-48s" % (stats(ec), stats(e0)))
    print("   UE LoS     %-48s" % stats(ec[~un]))
    print("   UE NLoS    %-48s" % stats(ec[un]))


if __name__ == "__main__":
    main()
