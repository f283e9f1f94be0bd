"""describe: the model, every named parameter, the drives, the network and the genome
layouts, for the page (which reads every name, range and default from here)."""

from __future__ import annotations

import dataclasses

import numpy as np

from .. import __version__
from ..arrays import Json, JsonValue
from ..engine import genome, trajectory
from ..engine.drives import WAVE, Z
from ..engine.fish import make_fish
from ..engine.model import MAX_PAIRS, N_PAIRS, describe_model
from ..engine.network import N_HIDDEN, N_VISION, network_shape
from ..engine.params import params_json, solvers_json
from ..engine.physics import unit
from ..engine.state import initial_state
from ..evolution.optim import params_json as optim_params_json
from ..evolution.run import RunConfig
from ..spec import spec_json, specs
from . import checks
from .codeinfo import code_info
from .names import camel_keys

# the protocol's name of each wave setting (camelCase across the boundary)
WAVE_NAMES = {"amplitude": "amplitude", "frequency": "frequency", "phase_lag": "phaseLag"}


def describe(params: JsonValue = None) -> Json:
    """The model, every named parameter and the genome layouts, for the page."""
    model = checks.model(params)
    raw = describe_model(model)
    bodies = [
        dict(
            length=float(b["length"]),
            height=[float(b["height_front"]), float(b["height_back"])],
            width=[float(b["width_front"]), float(b["width_back"])],
            comFromFront=float(b["com_from_front"]),
            mass=float(b["mass"]),
        )
        for b in raw["bodies"]
    ]
    s0 = initial_state(model, 1)
    X0, th0 = s0.X[:, None], s0.th[:, None]  # (1, 1), (1, 1, 6)
    rest = trajectory.body_poses(model, X0, th0)[0, 0]  # (bodies, 3)
    e0 = unit(th0)
    ends = trajectory.spring_ends(model, make_fish(model, 1), trajectory.body_positions(model, X0, e0), e0)[0, 0]
    return dict(
        pysimVersion=__version__,
        model=dict(
            bodies=bodies,
            nSprings=2 * N_PAIRS,
            jointLimitDeg=float(raw["joint_limit_deg"]),
            goals=[[float(x), float(y)] for x, y in raw["goals"]],
            goalRadius=float(model.params["goal_radius"]),
            restPose=[float(v) for v in rest.ravel()],
            restSpringEnds=[float(v) for v in np.stack((ends.real, ends.imag), -1).ravel()],
            dt=float(model.dt),
            steps=int(model.params["steps"]),
            raw=camel_keys(checks.plain(raw)),
        ),
        params=params_json(),
        # named sets of the time parameters (the page's "the paper's solver" toggle)
        solvers=solvers_json(),
        drives=drive_fields(),
        # the evolution configuration's range-checked fields (RunConfig's specs)
        config=config_fields(),
        network=network_json(N_PAIRS),
        # the network of every number of pair slots a layout has (layout_json's n_pairs:
        # 3, or 6 with the body plan), keyed "3", "6": the brain cell's names
        networks={str(n): network_json(n) for n in sorted({N_PAIRS, MAX_PAIRS})},
        genomeLayouts={str(k): camel_keys(genome.layout_json(v)) for k, v in genome.EXPERIMENTS.items()},
        # every mix of gene groups ("network,attachments" too) and Table 2's optimiser
        # parameters (defaults and paper|choice), for the evolution cell and share links
        genomeLayoutsByGroups=layouts_by_groups(),
        optimisers=optim_params_json(),
        # the code cell: limits, entry points, starters, the fields of obs and trace
        code=code_info(),
    )


def network_json(n_pairs: int) -> Json:
    """The network of n_pairs pair slots (network.network_shape): input and output names;
    the paper's 10-8-3 for 3 pairs, 16-8-6 for the body plan's 6 slots."""
    n_in, n_out = network_shape(n_pairs)
    n = n_pairs
    return dict(
        inputs=["cos θ1", "sin θ1", "cos θ2", "sin θ2"] + [f"spring {i + 1}" for i in range(n_in - N_VISION)],
        hidden=N_HIDDEN,
        outputs=[f"z{j + 1}" for j in range(n_out)],
        inputsDoc="θ1, θ2: signed angles from the forward-left and forward-right vision vectors to the goal; "
        f"spring i: (l_i − l0)/(σ l0) clipped to [−1, 1], springs [left 1-{n}, right 1-{n}]"
        + ("" if n == N_PAIRS else " (an absent spring: 0)"),
    )


def drive_fields() -> list[Json]:
    """The prescribed drives' settings (pysim.engine.drives.Z and WAVE), in params_json's shape."""
    wave = [spec_json(name, WAVE[k].default, WAVE[k], "drive") for k, name in WAVE_NAMES.items()]
    return [spec_json("z", Z.default, Z, "drive"), *wave]


def config_fields() -> list[Json]:
    """RunConfig's population, iterations and seed (their specs), in params_json's shape:
    the page checks a share link's against them (web/src/share/link.ts)."""
    defaults = {f.name: f.default for f in dataclasses.fields(RunConfig)}
    return [spec_json(name, defaults[name], s, "config") for name, s in specs(RunConfig).items()]


def layouts_by_groups() -> Json:
    """Gene layout (pysim.engine.genome.layout_json) of every mix of groups, keyed "network,springs"."""
    extra = [g for g in genome.GROUPS if g != "network"]
    out = {}
    for mask in range(2 ** len(extra)):
        groups = ("network", *(g for i, g in enumerate(extra) if mask >> i & 1))
        lay = camel_keys(genome.layout_json(groups))  # the protocol's names: startLo, allGroups
        out[",".join(lay["groups"])] = lay
    return out
