"""TUM trajectory files for the plot and analysis scripts (numpy only).

A TUM file: one pose per line, "stamp_s x y z qx qy qz qw", '#' comments.
The errors are as nr5g_report computes them: the estimate against the ground
truth linearly interpolated at the estimate's stamps, outside its span dropped.
"""
import numpy as np


def read_tum(path):
    """(N, 8) array: stamp_s x y z qx qy qz qw; fast path for comment-free files."""
    with open(path) as f:
        text = f.read()
    if "#" in text:
        text = "\n".join(l for l in text.splitlines() if not l.lstrip().startswith("#"))
    a = np.array(text.split(), dtype=float)
    if a.size % 8:
        raise ValueError(f"{path}: not 8 numbers per line")
    return a.reshape(-1, 8)


def errors_xy(gt, est):
    """Stamps and (N, 2) horizontal error vectors of est against gt."""
    t = est[:, 0]
    keep = (t >= gt[0, 0]) & (t <= gt[-1, 0])
    t = t[keep]
    gx = np.interp(t, gt[:, 0], gt[:, 1])
    gy = np.interp(t, gt[:, 0], gt[:, 2])
    return t, np.stack([est[keep, 1] - gx, est[keep, 2] - gy], 1)
