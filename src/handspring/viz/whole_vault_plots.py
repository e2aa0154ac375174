"""The whole vault in one figure: stick figures along the CoM path over table and mat, the CoM's
vertical velocity and the angular momentum against time, phases coloured."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

PHASE_STYLE = {1: ("table contact", "#d95f02"), 2: ("flight", "#1b9e77"), 3: ("landing", "#7570b3")}
TABLE_LENGTH = 1.20  # m (FIG)
STICK_EVERY_S = 0.08


def _sticks(ax, cols: dict, segments: list, colour_of) -> None:
    t = cols["time_s"]
    picks = np.unique(np.searchsorted(t, np.arange(t[0], t[-1], STICK_EVERY_S)))
    for i in [*picks, t.size - 1]:
        colour = colour_of(int(cols["phase"][i]))
        for a, b in segments:
            xa, ya = cols.get(f"stick_{a}_x_m"), cols.get(f"stick_{a}_y_m")
            xb, yb = cols.get(f"stick_{b}_x_m"), cols.get(f"stick_{b}_y_m")
            if xa is None or xb is None or not np.isfinite(xa[i] + xb[i]):
                continue
            ax.plot([xa[i], xb[i]], [ya[i], yb[i]], color=colour, lw=1.2, alpha=0.85)


def draw_apparatus(ax, x_end: float, mat_y: float) -> None:
    """The table (top at y = 0, from just behind the hands' first contact) and the landing mat
    (top at ``mat_y``) up to ``x_end`` (m), behind everything else."""
    ax.fill_between([-0.3, TABLE_LENGTH - 0.3], mat_y, 0.0, color="0.85", zorder=0, label="table")
    ax.fill_between([TABLE_LENGTH, x_end], mat_y - 0.2, mat_y, color="#c6dbef", zorder=0, label="landing mat")


def plot_whole_vault(cols: dict, segments: list, path: str | Path, title: str, mat_y: float,
                     recorded: dict | None = None) -> Path:
    """Write the figure for :func:`handspring.models.whole_vault_output.history_columns` output;
    ``recorded`` ({time_s, com_x_m, com_y_m, label}, NaN where not measured) adds a trial's CoM."""
    fig = plt.figure(figsize=(11, 8), constrained_layout=True)
    grid = fig.add_gridspec(2, 2, height_ratios=(1.6, 1.0))
    ax = fig.add_subplot(grid[0, :])
    phase = cols["phase"].astype(int)
    for p, (label, colour) in PHASE_STYLE.items():
        k = phase == p
        ax.plot(cols["com_x_m"][k], cols["com_y_m"][k], color=colour, lw=2.0, label=f"CoM, {label}")
    if recorded is not None:
        ax.plot(recorded["com_x_m"], recorded["com_y_m"], "k--", lw=1.2, label=recorded["label"])
    _sticks(ax, cols, segments, lambda p: PHASE_STYLE[p][1])
    draw_apparatus(ax, np.nanmax(cols["com_x_m"]) + 1.0, mat_y)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m, direction of travel)")
    ax.set_ylabel("y (m, 0 = table top)")
    ax.legend(fontsize=8, loc="upper right", ncol=2)
    t = cols["time_s"]
    for a, key, label in ((fig.add_subplot(grid[1, 0]), "com_vy_m_s", "CoM vertical velocity (m/s)"),
                          (fig.add_subplot(grid[1, 1]), "angular_momentum_kg_m2_s",
                           "angular momentum about the CoM (kg·m²/s)")):
        for p, (name, colour) in PHASE_STYLE.items():
            k = phase == p
            a.plot(t[k], cols[key][k], color=colour, label=name)
        a.set_xlabel("time (s)")
        a.set_ylabel(label)
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    fig.suptitle(title, fontsize=10)
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
