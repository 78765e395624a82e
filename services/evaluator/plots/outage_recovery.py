#!/usr/bin/python3
"""outage_recovery.py RUN_DIR [--outage START_S,LENGTH_S] [--estimates A,B] [--json FILE]:
how an estimate bridges a radio outage and how fast it recovers.

For every <scenario>/<profile>/ of RUN_DIR (a batch_runner or a DDS run: the
results layout of docs/evaluation.md) and every estimate (default localization
and ue_pose), the 2D error e(t) = |p_xy(t) - p_xy,gt(t)| at the estimate's own
stamps against ground_truth.tum linearly interpolated (as nr5g_report), then:

  pre_rmse      RMS of e over the 30 s before the outage, [t0 - 30, t0)
  pre_p95       95th percentile of e over the same window
  level         recovered level = max(3 pre_rmse, pre_p95)
  worst         max e during the outage [t0, t1)       (bounded?)
  drift         max over [t0, t1) of |e_xy(t) - e_xy(t0-)|, e_xy the error vector and
                t0- the last stamp before t0: the dead-reckoning drift alone, without
                the radio's own (biased) error it started from
  at_t1         e at the last stamp before t1          (the error the radio finds)
  recovery_s    tau >= 0: the first stamp t_r >= t1 with e <= level at every
                stamp of [t_r, t_r + 1 s), tau = t_r - t1; "never" if none
  e_plus2       e at t1 + 2 s (interpolated); max_plus2_10: max e over [t1 + 2, t1 + 10)
  first_fix_s   first ue_fix stamp >= t1, minus t1 (when the 5G fixes came back)

The outage [t0, t1) comes from --outage, else from RUN_DIR/<scenario>/bound.csv:
the longest stretch (> 1 s) between two PRS epochs that had a gNB (t0 = the
first epoch with n_gnbs == 0 in it, t1 = the first epoch with a gNB after it).
Needs numpy only.
Used for docs/estimation.md ("Field scenarios").
"""
import argparse
import json
import os
import sys

import numpy as np

from tum import errors_xy, read_tum

PRE_WINDOW_S = 30.0
HOLD_S = 1.0
GAP_S = 1.0  # a stretch without any gNB longer than this is an outage


def outage_from_bound(path):
    """(t0, t1) of the longest stretch without any gNB in bound.csv, or None: a
    run of epochs with n_gnbs == 0 (t0 = its first epoch, t1 = the first epoch
    with a gNB after it), or a gap of more than GAP_S between two epoch rows
    (a recorder that writes no row for a silent epoch)."""
    names, rows = None, []
    with open(path) as f:
        for line in f:
            s = line.strip()
            if not s:
                continue
            if names is None:
                names = [c.strip().lstrip("#").strip() for c in s.split(",")]
                continue
            rows.append(s.split(","))
    if names is None or "n_gnbs" not in names or "stamp_s" not in names or not rows:
        return None
    it, ig = names.index("stamp_s"), names.index("n_gnbs")
    a = np.array([[float(r[it]), float(r[ig])] for r in rows])
    lit = a[a[:, 1] > 0, 0]  # epochs with at least one gNB
    if len(lit) < 2:
        return None
    gaps = np.diff(lit)
    k = int(np.argmax(gaps))
    if gaps[k] <= GAP_S:
        return None
    # t0: the first silent epoch after lit[k] (or lit[k] + one period if none was written)
    silent = a[(a[:, 0] > lit[k]) & (a[:, 0] < lit[k + 1]), 0]
    period = float(np.median(np.diff(lit)))
    t0 = float(silent[0]) if len(silent) else float(lit[k] + period)
    return t0, float(lit[k + 1])


def recovery(t, e, t1, level):
    """First t_r >= t1 from which e <= level for HOLD_S; None if never."""
    after = t >= t1
    ta, ea = t[after], e[after]
    bad = np.flatnonzero(ea > level)
    for k in range(len(ta)):
        if ea[k] > level:
            continue
        # the next bad sample after k must be at least HOLD_S later
        nb = bad[np.searchsorted(bad, k):]
        if ta[-1] - ta[k] < HOLD_S:
            return None  # not enough data left to confirm
        if len(nb) == 0 or ta[nb[0]] - ta[k] >= HOLD_S:
            return float(ta[k] - t1)
    return None


def analyse(t, exy, t0, t1, fix_t=None):
    e = np.hypot(exy[:, 0], exy[:, 1])
    pre = (t >= t0 - PRE_WINDOW_S) & (t < t0)
    dur = (t >= t0) & (t < t1)
    if not pre.any() or not dur.any():
        return None
    e_t0 = exy[np.flatnonzero(pre)[-1]]
    pre_rmse = float(np.sqrt(np.mean(e[pre] ** 2)))
    pre_p95 = float(np.percentile(e[pre], 95))
    level = max(3.0 * pre_rmse, pre_p95)
    k_worst = int(np.argmax(np.where(dur, e, -1.0)))
    w2 = (t >= t1 + 2.0) & (t < t1 + 10.0)
    r = {
        "pre_rmse_m": pre_rmse,
        "pre_p95_m": pre_p95,
        "level_m": level,
        "worst_m": float(e[k_worst]),
        "worst_at_s": float(t[k_worst]),
        "drift_m": float(np.max(np.hypot(*(exy[dur] - e_t0).T))),
        "at_t1_m": float(e[dur][-1]),
        "recovery_s": recovery(t, e, t1, level),
        "e_plus2_m": float(np.interp(t1 + 2.0, t, e)) if t[-1] >= t1 + 2.0 else None,
        "max_plus2_10_m": float(e[w2].max()) if w2.any() else None,
        "first_fix_s": None,
    }
    if fix_t is not None:
        back = fix_t[fix_t >= t1]
        r["first_fix_s"] = float(back[0] - t1) if len(back) else None
    return r


def fmt(v, unit="", scale=1.0, prec=3):
    return "never" if v is None else f"{v * scale:.{prec}f}{unit}"


def main(argv):
    head, _, body = __doc__.partition("\n")
    ap = argparse.ArgumentParser(usage=head.rstrip(":"), description=body,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir")
    ap.add_argument("--outage", help="START_S,LENGTH_S (default: from bound.csv)")
    ap.add_argument("--estimates", default="localization,ue_pose")
    ap.add_argument("--json", help="also write the figures to this file")
    a = ap.parse_args(argv[1:])
    if not os.path.isdir(a.run_dir):
        print(f"outage_recovery: {a.run_dir} is not a directory", file=sys.stderr)
        return 2
    fixed = None
    if a.outage:
        s, l = (float(x) for x in a.outage.split(","))
        fixed = (s, s + l)
    out, found = {}, False
    for sc in sorted(os.listdir(a.run_dir)):
        sdir = os.path.join(a.run_dir, sc)
        gt_path = os.path.join(sdir, "ground_truth.tum")
        if not os.path.isfile(gt_path):
            continue
        span = fixed
        if span is None and os.path.isfile(os.path.join(sdir, "bound.csv")):
            span = outage_from_bound(os.path.join(sdir, "bound.csv"))
        if span is None:
            print(f"outage_recovery: {sc}: no outage (no epoch without gNBs in bound.csv; "
                  f"give --outage)", file=sys.stderr)
            continue
        t0, t1 = span
        gt = read_tum(gt_path)
        print(f"{sc}: outage [{t0:.3f}, {t1:.3f}) s ({t1 - t0:.2f} s); pre-outage window "
              f"[{t0 - PRE_WINDOW_S:.1f}, {t0:.1f}); level = max(3 pre RMSE, pre P95), hold {HOLD_S:g} s")
        print(f"  {'profile/estimate':<24} {'pre RMSE':>9} {'pre P95':>9} {'level':>9} {'worst':>9} "
              f"{'drift':>9} {'at t1':>9} {'recovery':>9} {'e(t1+2)':>9} {'max[+2,+10)':>11} {'1st fix':>8}")
        for prof in sorted(os.listdir(sdir)):
            pdir = os.path.join(sdir, prof)
            if not os.path.isdir(pdir) or prof == "plots":
                continue
            fx = os.path.join(pdir, "ue_fix.tum")
            fix_t = read_tum(fx)[:, 0] if os.path.isfile(fx) and os.path.getsize(fx) > 0 else None
            for name in a.estimates.split(","):
                f = os.path.join(pdir, name + ".tum")
                if not os.path.isfile(f) or os.path.getsize(f) == 0:
                    continue
                t, exy = errors_xy(gt, read_tum(f))
                r = analyse(t, exy, t0, t1, fix_t)
                if r is None:
                    print(f"  {prof + '/' + name:<24} no samples before or during the outage")
                    continue
                found = True
                r.update(outage_start_s=t0, outage_end_s=t1)
                out.setdefault(sc, {}).setdefault(prof, {})[name] = r
                print(f"  {prof + '/' + name:<24} {fmt(r['pre_rmse_m'], '', 1e3):>9} "
                      f"{fmt(r['pre_p95_m'], '', 1e3):>9} {fmt(r['level_m'], '', 1e3):>9} "
                      f"{fmt(r['worst_m'], '', 1e3, 1):>9} {fmt(r['drift_m'], '', 1e3, 1):>9} "
                      f"{fmt(r['at_t1_m'], '', 1e3, 1):>9} "
                      f"{fmt(r['recovery_s'], ' s', 1, 2):>9} {fmt(r['e_plus2_m'], '', 1e3):>9} "
                      f"{fmt(r['max_plus2_10_m'], '', 1e3):>11} {fmt(r['first_fix_s'], ' s', 1, 2) if fix_t is not None else '-':>8}")
        print("  (errors in mm; recovery and 1st fix in s after t1)")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(out, f, indent=2)
    if not found:
        print(f"outage_recovery: nothing to analyse under {a.run_dir}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
