#!/usr/bin/python3
"""antenna_point.py RUN_DIR [ESTIMATE]: where an estimate's 2D error comes from.

A 5G fix locates the UE antenna (1 m above the base); localization and ue_pose
are scored at the base. This moves the estimate to the antenna with its own
attitude (p_A = p_B + R(q) p_AinB, p_AinB = [0, 0, 1]) and scores it against
ground_truth_antenna.tum, next to the fixes and the error of the lever arm's
horizontal part (attitude error x 1 m). Default estimate: localization.
Used for docs/estimation.md ("Base point vs antenna point").
"""
import os
import sys

import numpy as np


def rms_mm(e):
    return 1e3 * np.sqrt(np.mean(np.sum(e ** 2, 1))) if len(e) else float("nan")


def lever_xy(q):  # horizontal part of R(q) [0, 0, 1], TUM q = (qx, qy, qz, qw)
    qx, qy, qz, qw = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    return np.stack([2 * (qx * qz + qw * qy), 2 * (qy * qz - qw * qx)], 1)


def at(track, t, cols):
    return np.stack([np.interp(t, track[:, 0], track[:, c]) for c in cols], 1)


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    run, name = sys.argv[1], (sys.argv[2] if len(sys.argv) > 2 else "localization")
    for sc in sorted(os.listdir(run)):
        sdir = os.path.join(run, sc)
        if not os.path.isfile(os.path.join(sdir, "ground_truth_antenna.tum")):
            continue
        gt = np.loadtxt(os.path.join(sdir, "ground_truth.tum"))
        gta = np.loadtxt(os.path.join(sdir, "ground_truth_antenna.tum"))
        for prof in sorted(os.listdir(sdir)):
            f = os.path.join(sdir, prof, name + ".tum")
            fx = os.path.join(sdir, prof, "ue_fix.tum")
            if not (os.path.isfile(f) and os.path.isfile(fx)):
                continue
            est, fix = np.loadtxt(f), np.loadtxt(fx)
            t = est[:, 0]
            base = rms_mm(est[:, 1:3] - at(gt, t, (1, 2)))
            ant = rms_mm(est[:, 1:3] + lever_xy(est[:, 4:8]) - at(gta, t, (1, 2)))
            tilt = rms_mm(lever_xy(est[:, 4:8]) - lever_xy(at(gt, t, (4, 5, 6, 7))))
            fixe = rms_mm(fix[:, 1:3] - at(gta, fix[:, 0], (1, 2)))
            print(f"{sc}/{prof} {name}: 2D RMSE at the base {base:.3f} mm, at the antenna {ant:.3f} mm; "
                  f"ue_fix {fixe:.3f} mm; lever-arm (attitude) error {tilt:.3f} mm")
    return 0


if __name__ == "__main__":
    sys.exit(main())
