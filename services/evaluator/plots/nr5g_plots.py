#!/usr/bin/python3
"""nr5g_plots.py RUN_DIR: the paper's figures of a run, as PNG.

Per <scenario>/<profile>/ (results layout, docs/evaluation.md) into
<scenario>/<profile>/plots/:
  trajectories.png  ground truth, 5G fixes, EKF, NR5G-SAM, RSSI pose (paper Figs. 7-8)
  errors.png        2D error over time, prior/post segments marked (Figs. 9b, 10)
  rem_<name>.png    one per rem*.csv found under the profile folder: per-gNB
                    REM heat maps (Figs. 11-12) and the global REM (Figs. 12-13)

The split between the prior and post segments is read from RUN_DIR/summary.json
(written by nr5g_report; run that first). Uses matplotlib's Agg backend and
numpy only (Debian python3-matplotlib, python3-numpy); nothing is installed.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from tum import errors_xy, read_tum  # noqa: E402

# Estimate file stem -> (label, colour, style); colours follow the paper's
# figures (5G positioning green, NR5G-SAM/FEB red, RSSI/BEB cyan).
ESTIMATES = [
    ("ue_fix", "5G positioning (ue_fix)", "tab:green", "points"),
    ("ue_pose", "EKF (ue_pose)", "tab:blue", "line"),
    ("localization", "NR5G-SAM (localization)", "tab:red", "line"),
    ("rssi_pose", "RSSI (rssi_pose)", "c", "points"),
]
MAX_PLOT_POINTS = 20000  # decimation per series: the PNG does not need 200 Hz


def errors_2d(gt, est):
    """Stamps and |e_xy| of est against gt linearly interpolated (as nr5g_report)."""
    t, e = errors_xy(gt, est)
    return t, np.hypot(e[:, 0], e[:, 1])


def legend(ax, **kw):
    """A legend whose point markers are readable (the data uses 1.5 pt dots)."""
    leg = ax.legend(fontsize=8, **kw)
    for h in getattr(leg, "legend_handles", None) or getattr(leg, "legendHandles", []):
        if hasattr(h, "get_marker") and h.get_marker() == ".":
            h.set_markersize(8)
    return leg


def decimate(a):
    step = max(1, len(a) // MAX_PLOT_POINTS)
    return a[::step]


def load_summary(run_dir):
    path = os.path.join(run_dir, "summary.json")
    if not os.path.exists(path):
        print(f"nr5g_plots: {path} missing (run nr5g_report first): no segment marks", file=sys.stderr)
        return {}
    with open(path) as f:
        return json.load(f)


def split_of(summary, scenario):
    seg = summary.get("scenarios", {}).get(scenario, {}).get("segments", {})
    return seg.get("split_s") if seg.get("known") else None


def plot_trajectories(out, title, gt, tracks, split_s):
    fig, ax = plt.subplots(figsize=(8, 6.5))
    g = decimate(gt)
    ax.plot(g[:, 1], g[:, 2], color="k", lw=1.2, label="ground truth")
    for stem, label, colour, style in ESTIMATES:
        if stem not in tracks:
            continue
        a = decimate(tracks[stem])
        if style == "points":
            ax.plot(a[:, 1], a[:, 2], ".", ms=1.5, color=colour, alpha=0.6, label=label)
        else:
            ax.plot(a[:, 1], a[:, 2], color=colour, lw=0.9, alpha=0.9, label=label)
    if split_s is not None and gt[0, 0] <= split_s <= gt[-1, 0]:
        sx, sy = np.interp(split_s, gt[:, 0], gt[:, 1]), np.interp(split_s, gt[:, 0], gt[:, 2])
        ax.plot(sx, sy, "kx", ms=9, mew=2, label=f"prior/post split ({split_s:.1f} s)")
    ax.plot(gt[0, 1], gt[0, 2], "ko", ms=5, mfc="none", label="start")
    ax.set_xlabel("x (m, east)")
    ax.set_ylabel("y (m, north)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.set_title(title)
    legend(ax, loc="best")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def plot_errors(out, title, gt, gt_antenna, tracks, split_s):
    fig, ax = plt.subplots(figsize=(10, 4.5))
    t_end = gt[-1, 0]
    floor = 1e-4  # log axis: errors below 0.1 mm are drawn at 0.1 mm
    for stem, label, colour, style in ESTIMATES:
        if stem not in tracks:
            continue
        ref = gt_antenna if stem == "ue_fix" and gt_antenna is not None else gt
        t, e = errors_2d(ref, tracks[stem])
        if len(t) == 0:
            continue
        rmse = float(np.sqrt(np.mean(e * e)))
        t, e = decimate(t), np.maximum(decimate(e), floor)
        kw = dict(color=colour, label=f"{label}: RMSE {rmse:.3g} m")
        if style == "points":
            ax.plot(t, e, ".", ms=1.5, alpha=0.5, **kw)
        else:
            ax.plot(t, e, lw=0.8, **kw)
    if split_s is not None and split_s <= t_end:
        ax.axvline(split_s, color="k", ls="--", lw=1)
        ax.axvspan(split_s, t_end, color="0.85", alpha=0.5, zorder=0, label="post segment")
    ax.set_yscale("log")
    ax.set_xlabel("scenario time (s)")
    ax.set_ylabel("2D error (m)")
    ax.grid(True, which="both", alpha=0.3)
    ax.set_title(title)
    legend(ax, loc="upper left")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def read_rem_csv(path):
    """Column names and data of a REM export: '#' header lines (the last one
    with commas names the columns) or a plain header line; numeric rows."""
    names, rows = None, []
    with open(path) as f:
        for line in f:
            s = line.strip()
            if not s:
                continue
            if s.startswith("#"):
                h = s.lstrip("#").strip()
                if "," in h and "x_m" in h:
                    names = [c.strip() for c in h.split(",")]
                continue
            if names is None and "x_m" in s:
                names = [c.strip() for c in s.split(",")]
                continue
            rows.append(s)
    if names is None or not rows:
        return None, None
    data = np.loadtxt(rows, delimiter=",", ndmin=2)
    return names, data


def grid_of(x, y, v):
    """Scattered cell centres to a (ny, nx) grid with NaN where no cell was given."""
    xs, ys = np.unique(x), np.unique(y)
    g = np.full((len(ys), len(xs)), np.nan)
    g[np.searchsorted(ys, y), np.searchsorted(xs, x)] = v
    return xs, ys, g


def edges(c):
    if len(c) == 1:
        return np.array([c[0] - 0.5, c[0] + 0.5])
    mid = 0.5 * (c[1:] + c[:-1])
    return np.concatenate([[c[0] - (mid[0] - c[0])], mid, [c[-1] + (c[-1] - mid[-1])]])


def heat(ax, x, y, v, title, gt=None, label="dBm", zoom=None):
    xs, ys, g = grid_of(x, y, v)
    g = np.ma.masked_invalid(g)
    dx, dy = np.diff(xs), np.diff(ys)
    regular = len(xs) > 1 and len(ys) > 1 and np.allclose(dx, dx[0]) and np.allclose(dy, dy[0])
    if regular:  # imshow is far faster than pcolormesh on 100k+ cells
        ext = [xs[0] - dx[0] / 2, xs[-1] + dx[0] / 2, ys[0] - dy[0] / 2, ys[-1] + dy[0] / 2]
        m = ax.imshow(g, origin="lower", extent=ext, cmap="viridis", interpolation="nearest", aspect="equal")
    else:
        m = ax.pcolormesh(edges(xs), edges(ys), g, cmap="viridis", shading="flat")
        ax.set_aspect("equal", adjustable="box")
    if gt is not None:
        ax.plot(gt[:, 1], gt[:, 2], color="w", lw=0.6, alpha=0.7)
    if zoom is not None:
        inside = (x >= zoom[0]) & (x <= zoom[1]) & (y >= zoom[2]) & (y <= zoom[3]) & np.isfinite(v)
        if inside.any():  # colour scale of the cells shown, not of the whole grid
            lo, hi = float(np.min(v[inside])), float(np.max(v[inside]))
            m.set_clim(lo, hi if hi > lo else lo + 1e-6)
        ax.set_xlim(zoom[0], zoom[1])
        ax.set_ylim(zoom[2], zoom[3])
    ax.set_title(title, fontsize=9)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    plt.colorbar(m, ax=ax, label=label, shrink=0.8)


def field_box(gt, margin=15.0):
    """The area the robot drove in, for panels of measured cells."""
    return (gt[:, 1].min() - margin, gt[:, 1].max() + margin, gt[:, 2].min() - margin, gt[:, 2].max() + margin)


def plot_rem(out, title, names, data, gt):
    col = {n: i for i, n in enumerate(names)}
    if "x_m" not in col or "y_m" not in col:
        raise ValueError("no x_m, y_m columns")
    x, y = data[:, col["x_m"]], data[:, col["y_m"]]
    rss = [n for n in names if n.startswith("rss_")]
    if rss:  # the global REM (paper Eq. 16): one layer per gNB and their maximum
        panels = [(data[:, col[n]], f"gNB {n[4:]}") for n in rss]
        panels.append((np.nanmax(np.column_stack([p for p, _ in panels]), axis=1)
                       if len(panels) > 1 else panels[0][0], "global (max over gNBs)"))
        # nanmax of an all-NaN row warns; those cells are simply empty.
        ncol = min(3, len(panels))
        nrow = (len(panels) + ncol - 1) // ncol
        fig, axes = plt.subplots(nrow, ncol, figsize=(4.6 * ncol, 3.8 * nrow), squeeze=False)
        for ax, (v, t) in zip(axes.flat, panels):
            heat(ax, x, y, v, t, gt)
        for ax in list(axes.flat)[len(panels):]:
            ax.axis("off")
    else:  # a per-gNB layer: the map (Fig. 11) and, over the field, where it was measured
        if "mean_dbm" not in col:
            raise ValueError("neither rss_<id> nor mean_dbm columns")
        panels = [("mean_dbm", "mean RSS (whole grid)", "dBm", None)]
        box = field_box(gt) if gt is not None and len(gt) else None
        panels += [("mean_dbm", "mean RSS (field)", "dBm", box)]
        if "count" in col:
            cnt = data[:, col["count"]]
            panels += [("count", "measurements per cell (field)", "samples", box)]
        fig, axes = plt.subplots(1, len(panels), figsize=(4.6 * len(panels), 4.0), squeeze=False)
        for ax, (c, t, unit, zoom) in zip(axes.flat, panels):
            v = data[:, col[c]]
            if c == "count":
                v = np.where(cnt > 0, cnt, np.nan)  # unmeasured cells stay blank
            heat(ax, x, y, v, t, gt, unit, zoom)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    plt.close(fig)


def main(argv):
    if len(argv) != 2 or argv[1] in ("-h", "--help"):
        print(__doc__.strip(), file=sys.stderr)
        return 0 if len(argv) == 2 else 2
    run_dir = argv[1]
    if not os.path.isdir(run_dir):
        print(f"nr5g_plots: {run_dir} is not a directory", file=sys.stderr)
        return 2
    summary = load_summary(run_dir)
    written, failed = [], 0
    np.seterr(all="ignore")
    import warnings

    warnings.filterwarnings("ignore", category=RuntimeWarning)
    for scenario in sorted(os.listdir(run_dir)):
        sdir = os.path.join(run_dir, scenario)
        gt_path = os.path.join(sdir, "ground_truth.tum")
        if not os.path.isfile(gt_path):
            continue
        gt = read_tum(gt_path)
        ant_path = os.path.join(sdir, "ground_truth_antenna.tum")
        gt_antenna = read_tum(ant_path) if os.path.isfile(ant_path) else None
        split_s = split_of(summary, scenario)
        for profile in sorted(os.listdir(sdir)):
            pdir = os.path.join(sdir, profile)
            if not os.path.isdir(pdir) or profile == "plots":
                continue
            tracks = {}
            for stem, *_ in ESTIMATES:
                p = os.path.join(pdir, stem + ".tum")
                if os.path.isfile(p) and os.path.getsize(p) > 0:
                    tracks[stem] = read_tum(p)
            rems = []
            for root, dirs, files in os.walk(pdir):
                dirs[:] = [d for d in dirs if d != "plots"]
                rems += [os.path.join(root, f) for f in files if f.startswith("rem") and f.endswith(".csv")]
            if not tracks and not rems:
                continue
            odir = os.path.join(pdir, "plots")
            os.makedirs(odir, exist_ok=True)
            title = f"{scenario} / {profile}"
            jobs = []
            if tracks:
                jobs.append(("trajectories.png", lambda o: plot_trajectories(o, title, gt, tracks, split_s)))
                jobs.append(("errors.png", lambda o: plot_errors(o, title, gt, gt_antenna, tracks, split_s)))
            for r in sorted(rems):
                stem = os.path.splitext(os.path.basename(r))[0]

                def rem_job(o, r=r, stem=stem):
                    names, data = read_rem_csv(r)
                    if names is None:
                        raise ValueError("no header or no rows")
                    plot_rem(o, f"{title}: {stem}", names, data, gt)

                jobs.append((stem + ".png", rem_job))
            for name, job in jobs:
                out = os.path.join(odir, name)
                try:
                    job(out)
                    written.append(out)
                except Exception as e:  # one bad input must not cost the other figures
                    failed += 1
                    plt.close("all")
                    print(f"nr5g_plots: {out}: {e}", file=sys.stderr)
    for w in written:
        print(w)
    if not written:
        print(f"nr5g_plots: nothing to plot under {run_dir}", file=sys.stderr)
    return 1 if failed or not written else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
