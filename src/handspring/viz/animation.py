"""Animations and graphics sequences of a saved result (``handspring animate``).

Drawn from the saved columns: the stick figure (:mod:`handspring.models.stick_figure`),
the contact surface as a line through the contact points' surface (the
table top, schematic; the mat's top layer), the contact points, and the
total contact force as an arrow from the points' mean position (1 mm per
10 N). The title says where the data came from.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.animation import FuncAnimation, PillowWriter  # noqa: E402

from handspring.errors import InputError  # noqa: E402
from handspring.models.stick_figure import points_at  # noqa: E402

FORCE_SCALE = 1e-4  # m per N


def _contacts(cols):
    return [k[: -len("_normal_force_N")] for k in cols if k.endswith("_normal_force_N") and f"{k[:-15]}_x_m" in cols]


def _extent(cols, segments):
    names = {p for seg in segments for p in seg}
    xy = np.concatenate([points_at(cols, n) for n in names])
    lo, hi = xy.min(axis=0), xy.max(axis=0)
    pad = 0.15 * max(hi - lo) + 0.1
    return lo - pad, hi + pad


def _draw(ax, cols, segments, i, contacts, colour="k", offset=0.0, force=True):
    for a, b in segments:
        pa, pb = points_at(cols, a)[i], points_at(cols, b)[i]
        ax.plot([pa[0] + offset, pb[0] + offset], [pa[1], pb[1]], "-", color=colour, lw=2.2,
                solid_capstyle="round")
    if not contacts:
        return
    xy = np.array([[cols[f"{c}_x_m"][i], cols[f"{c}_y_m"][i]] for c in contacts])
    ax.plot(xy[:, 0] + offset, xy[:, 1], "o", color="tab:red", ms=3)
    fn = sum(cols[f"{c}_normal_force_N"][i] for c in contacts)
    ft = sum(cols[f"{c}_tangential_force_N"][i] for c in contacts)
    if force and abs(fn) + abs(ft) > 1.0:
        start = xy.mean(axis=0)
        ax.annotate("", xy=(start[0] + offset + FORCE_SCALE * ft, start[1] + FORCE_SCALE * fn),
                    xytext=(start[0] + offset, start[1]), arrowprops=dict(arrowstyle="->", color="tab:red", lw=1.5))


def _surface(ax, cols, contacts, i, lo, hi):
    y = min(cols[f"{c}_y_m"][i] for c in contacts) if contacts else 0.0
    ax.plot([lo[0], hi[0]], [min(y, 0.0), min(y, 0.0)], color="0.55", lw=3, zorder=0)


def animate(cols: dict, meta: dict, path, fps: int = 25, step_s: float = 0.004, progress=None) -> Path:
    """Write a GIF (or MP4 if ffmpeg is available) of the stick figure over time.

    ``progress(done, total)`` is called after every rendered frame."""
    segments = meta.get("stick_segments")
    if not segments:
        raise InputError(path, "stick_segments", "the result has no stick-figure points; re-run with --save")
    path = Path(path)
    if path.suffix not in (".gif", ".mp4"):
        raise InputError(path, "(suffix)", "animations are .gif or .mp4")
    t = cols["time_s"]
    frames = np.unique(np.searchsorted(t, np.arange(t[0], t[-1] + 1e-12, step_s)).clip(0, t.size - 1))
    contacts = _contacts(cols)
    lo, hi = _extent(cols, segments)
    fig, ax = plt.subplots(figsize=(6, 6 * (hi[1] - lo[1]) / max(hi[0] - lo[0], 1e-9)))
    origin = str(meta.get("data_origin", "unknown"))
    label = "GENERATED demonstration data" if origin == "generated" else origin

    def frame(j):
        ax.clear()
        i = frames[j]
        _surface(ax, cols, contacts, i, lo, hi)
        _draw(ax, cols, segments, i, contacts)
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.set_aspect("equal")
        ax.set_title(f"{meta.get('kind', '')} t = {1e3 * t[i]:.0f} ms ({label})", fontsize=9)
        ax.set_xlabel("x (m)")

    anim = FuncAnimation(fig, frame, frames=len(frames))
    if path.suffix == ".mp4":
        from matplotlib.animation import FFMpegWriter

        if not FFMpegWriter.isAvailable():
            plt.close(fig)
            raise InputError(path, "(suffix)", "MP4 needs ffmpeg, which is not installed; write a .gif")
        anim.save(path, writer=FFMpegWriter(fps=fps), progress_callback=progress)
    else:
        anim.save(path, writer=PillowWriter(fps=fps), progress_callback=progress)
    plt.close(fig)
    return path


def sequence(cols: dict, meta: dict, path, n: int = 8) -> Path:
    """A graphics sequence (the vault paper's Figure 5 style): n stick figures left to right."""
    segments = meta.get("stick_segments")
    if not segments:
        raise InputError(path, "stick_segments", "the result has no stick-figure points; re-run with --save")
    t = cols["time_s"]
    idx = np.linspace(0, t.size - 1, n).round().astype(int)
    lo, hi = _extent(cols, segments)
    width = hi[0] - lo[0]
    contacts = _contacts(cols)
    fig, ax = plt.subplots(figsize=(1.6 * n, 3.2))
    for j, i in enumerate(idx):
        _draw(ax, cols, segments, i, contacts, offset=j * width, force=False)
        ax.text(j * width + 0.5 * (lo[0] + hi[0]), hi[1], f"{1e3 * t[i]:.0f} ms", ha="center", fontsize=8)
    ax.axhline(0.0, color="0.6", lw=2, zorder=0)
    ax.set_aspect("equal")
    ax.axis("off")
    origin = str(meta.get("data_origin", "unknown"))
    ax.set_title(f"simulated sequence ({'GENERATED demonstration data' if origin == 'generated' else origin})",
                 fontsize=9, pad=22)
    path = Path(path)
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)
    return path
