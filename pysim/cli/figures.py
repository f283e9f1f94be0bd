"""`python -m pysim figures RUN.json [RUN2.json ...] --out docs/` (added to pysim.cli's parser).

PNG figures like the paper's Figs. 4-8, for each run or genome file:
  NAME-path.png     path to goal 0: centre of mass, head and tail (Figs. 4, 6), and the head's
                    and tail's lateral deviation from the mean swimming line (Fig. 8)
  NAME-joints.png   the five joint angles from 2 s to 3 s (Fig. 5)
  NAME-springs.png  the body outline with the spring attachment points (Fig. 7), of every
                    pair the fish has (an evolved body plan's too)
and with several files also compare-head.png (head deviation of each, Fig. 8).
NAME is the file's name without .json, or --name (one file) / --prefix.

matplotlib is an optional extra (`pip install -c constraints-figures.txt ".[figures]"`);
pysim itself and the web app never import it.
"""

from __future__ import annotations

import argparse
import os
import sys
from types import ModuleType
from typing import TYPE_CHECKING, TypeAlias

import numpy as np

from ..arrays import ArrayLike, ComplexArray, FloatArray, Json
from ..engine.fish import attachment_offsets, make_fish
from ..errors import FieldError
from ..results import analysis
from ..results.filecheck import FileFormatError
from ..results.files import load_genome
from .common import Subparsers, in_range

if TYPE_CHECKING:  # imported where used: the figures command imports the engine when it runs
    from ..engine.model import Model
    from ..results.analysis import Replay

# what compare_head draws of each genome: (label, its analyse() measures, its replay)
Head: TypeAlias = "tuple[str, Json, Replay]"

INSTALL_HINT = (
    'matplotlib is not installed; it is the optional extra "figures": '
    'pip install -c constraints-figures.txt ".[figures]" (from the repository root)'
)
JOINT_WINDOW = (2.0, 3.0)  # s, as the paper's Fig. 5


def add_commands(subparsers: Subparsers) -> None:
    p = subparsers.add_parser(
        "figures", help="PNG figures of runs (paper Figs. 4-8; needs matplotlib)", description=__doc__.split("\n\n")[0]
    )
    p.add_argument("files", nargs="+", metavar="RUN.json", help="run or genome files")
    p.add_argument("--out", default=".", help="folder for the PNG files (default .)")
    p.add_argument("--name", default=None, help="file name stem (one input file only)")
    p.add_argument("--prefix", default="", help="prepended to every file name")
    p.add_argument("--label", action="append", default=[], help="legend label per file (repeatable, in order)")
    p.add_argument("--dpi", type=int, default=120)
    p.set_defaults(func=cmd_figures)


def _pyplot() -> ModuleType | None:
    """matplotlib.pyplot on the Agg backend, or None without the "figures" extra."""
    try:
        import matplotlib  # lazy: the optional "figures" extra; absent, the command says how to install it
    except ImportError:
        return None
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # lazy: after matplotlib.use("Agg"), which must come first

    return plt


def cmd_figures(a: argparse.Namespace) -> int:

    if a.name is not None and len(a.files) != 1:
        raise FieldError(
            "--name", "a name only with one input file", a.name, message=f"--name: only with one input file (got {len(a.files)})"
        )
    if a.label and len(a.label) != len(a.files):
        raise FieldError(
            "--label",
            f"one per file ({len(a.files)})",
            a.label,
            message=f"--label: give one per file ({len(a.files)}), got {len(a.label)}",
        )
    in_range(a.dpi, "--dpi", 20, 600)
    try:
        genomes = [load_genome(f) for f in a.files]
    except FileFormatError as e:
        raise FieldError("RUN.json", "a valid pysim file", message=str(e)) from None
    plt = _pyplot()
    if plt is None:
        raise FieldError("figures", "matplotlib installed", message=INSTALL_HINT)
    os.makedirs(a.out, exist_ok=True)
    written: list[str] = []
    heads: list[Head] = []
    for i, (path, g) in enumerate(zip(a.files, genomes)):
        stem = a.name or os.path.basename(path).removesuffix(".json")
        label = a.label[i] if a.label else stem
        written += make_figures(plt, g, os.path.join(a.out, a.prefix + stem), label, a.dpi, heads)
    if len(genomes) > 1:
        written.append(compare_head(plt, heads, os.path.join(a.out, a.prefix + "compare-head.png"), a.dpi))
    for w in written:
        print(f"figures: wrote {w}", file=sys.stderr)
    return 0


def make_figures(plt: ModuleType, g: Json, base: str, label: str, dpi: int, heads: list[Head] | None = None) -> list[str]:
    """Write BASE-path.png, BASE-joints.png, BASE-springs.png for one loaded genome."""

    rep = analysis.replay(g)
    m = analysis.analyse(g, rep)
    if heads is not None:
        heads.append((label, m, rep))
    out = [f"{base}-path.png", f"{base}-joints.png", f"{base}-springs.png"]
    fig_path(plt, rep, m, label, out[0], dpi)
    fig_joints(plt, rep, label, out[1], dpi)
    fig_springs(plt, rep, label, out[2], dpi)
    return out


def _xy(c: ArrayLike) -> tuple[FloatArray, FloatArray]:
    return np.real(c), np.imag(c)


def _title(label: str, m: Json) -> str:
    reach = m["reach_time"][0]
    return f"{label}: fitness {m['fitness']:.4g}; goal 0 " + (
        f"reached at {reach:.2f} s" if reach is not None else f"not reached in {m['trial']:.1f} s"
    )


def fig_path(plt: ModuleType, rep: Replay, m: Json, label: str, path: str, dpi: int) -> None:

    tr, i = rep.traj, rep.goals.index(0)
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.2), gridspec_kw={"width_ratios": [1.3, 1]})
    ax.plot(*_xy(tr["com"][i]), color="0.5", lw=1, ls="--", label="centre of mass")
    ax.plot(*_xy(tr["head"][i]), color="tab:blue", lw=1.2, label="head tip")
    ax.plot(*_xy(tr["tail"][i]), color="tab:red", lw=1.2, label="tail tip")
    goal = tr["goal"][i]
    r = rep.model.params["goal_radius"]
    ax.add_patch(plt.Circle(_xy(goal), r, color="tab:green", alpha=0.3))
    ax.plot(*_xy(goal), "x", color="tab:green", ms=8, label="goal 0")
    ax.plot(0, 0, "ko", ms=3)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    ax.set_title("path to goal 0", fontsize=10)
    amp = analysis.lateral_amplitudes(tr["t"], tr["com"][i], tr["head"][i], tr["tail"][i], t_end=m["reach_time"][0])
    if amp["t"] is not None:
        bx.plot(amp["t"], amp["head_deviation"], color="tab:blue", label=f"head (peak-to-peak {amp['head_amplitude']:.3f} m)")
        bx.plot(amp["t"], amp["tail_deviation"], color="tab:red", label=f"tail (peak-to-peak {amp['tail_amplitude']:.3f} m)")
        bx.legend(fontsize=8, loc="upper right")
    else:
        bx.text(0.5, 0.5, "too short to measure\n(window from 1 s)", ha="center", va="center", transform=bx.transAxes)
    bx.axhline(0, color="0.5", lw=0.8)
    bx.set_xlabel("t (s)")
    bx.set_ylabel("lateral deviation from the mean swimming line (m)")
    bx.grid(alpha=0.3)
    bx.set_title("head and tail swing", fontsize=10)
    fig.suptitle(_title(label, m), fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)


def fig_joints(plt: ModuleType, rep: Replay, label: str, path: str, dpi: int) -> None:
    tr, i = rep.traj, rep.goals.index(0)
    t = tr["t"]
    t0, t1 = JOINT_WINDOW
    note = ""
    if t[-1] < t1:  # a shortened trial: its last second
        t1 = float(t[-1])
        t0 = max(0.0, t1 - 1.0)
        note = f" (trial of {t[-1]:.1f} s: the last {t1 - t0:.1f} s)"
    sel = (t >= t0 - 1e-9) & (t <= t1 + 1e-9)
    fig, ax = plt.subplots(figsize=(8, 4))
    colors = plt.get_cmap("viridis")(np.linspace(0, 0.9, 5))
    for j in range(5):
        ax.plot(t[sel], np.rad2deg(tr["joint_angle"][i][sel, j]), color=colors[j], label=f"joint {j + 1}")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("joint angle (deg)")
    ax.set_title(f"{label}: joint angles, joint 1 (head) to 5 (tail){note}", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, ncol=5, loc="upper center", bbox_to_anchor=(0.5, -0.15))
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)


def body_outlines(model: Model) -> ComplexArray:
    """Top-view outline of each body in the straight pose (x ahead, y left, m): (6, 4) complex."""
    centre = model.D.sum(axis=1)  # every e = 1
    front = centre + model.com
    back = front - model.length
    w0, w1 = model.tab[:, 3] / 2, model.tab[:, 4] / 2
    out: ComplexArray = np.stack((front + 1j * w0, back + 1j * w1, back - 1j * w1, front - 1j * w0), axis=1)
    return out


def fig_springs(plt: ModuleType, rep: Replay, label: str, path: str, dpi: int) -> None:
    """The straight body with each spring pair the fish has, wherever it attaches and
    whichever bodies it joins (the paper's three pairs, or an evolved body plan's)."""

    model, fish = rep.model, rep.fish
    n = fish.n_pairs
    centre = model.D.sum(axis=1)
    bodies = fish.ends[0]  # (springs, 2): [front, back] body of each
    front, back = bodies[:n, 0], bodies[:n, 1]
    fig, ax = plt.subplots(figsize=(10, 2.8))
    for poly in body_outlines(model):
        ax.fill(*_xy(poly), facecolor="0.92", edgecolor="0.3", lw=1)
    # the same bodies' side centres (the model's attach_u, attach_v), for comparison
    side = make_fish(model, 1, front=front[None], back=back[None])
    default = centre[bodies] + attachment_offsets(model, side)[0]
    ends = centre[bodies] + attachment_offsets(model, fish)[0]  # (springs, 2 ends)
    colors = plt.get_cmap("tab10")(np.arange(n) % 10)
    for shown, s in enumerate(np.flatnonzero(fish.on[0])):
        j, left = s % n, s < n
        ax.plot(
            *_xy(default[s]),
            color="0.6",
            lw=0.8,
            ls=":",
            marker="o",
            mfc="none",
            ms=4,
            label="default attachment (side centre)" if shown == 0 else None,
        )
        a, c = int(front[j]), int(back[j])
        ax.plot(
            *_xy(ends[s]),
            color=colors[j],
            lw=1.5,
            marker="o",
            ms=5,
            ls="-" if left else "--",
            label=f"pair {j} (body {a} to {c}, {c - a} joint{'s' if c - a > 1 else ''})" if left else None,
        )
    ax.set_aspect("equal")
    ax.set_xlabel("x along the fish (m), head to the right")
    ax.set_ylabel("y (m), left up")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    pairs = int(fish.on[0, :n].sum())
    ax.set_title(
        f"{label}: spring attachment points of {pairs} pair{'s' if pairs != 1 else ''} "
        "(bodies 0 head to 5 tail; solid left, dashed right spring)",
        fontsize=10,
    )
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)


def compare_head(plt: ModuleType, heads: list[Head], path: str, dpi: int) -> str:

    fig, ax = plt.subplots(figsize=(8, 4))
    for label, m, rep in heads:
        tr, i = rep.traj, rep.goals.index(0)
        amp = analysis.lateral_amplitudes(tr["t"], tr["com"][i], tr["head"][i], tr["tail"][i], t_end=m["reach_time"][0])
        if amp["t"] is not None:
            ax.plot(amp["t"], amp["head_deviation"], label=f"{label} (peak-to-peak {amp['head_amplitude']:.3f} m)")
    ax.axhline(0, color="0.5", lw=0.8)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("head lateral deviation (m)")
    ax.set_title("head swing towards goal 0", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path
