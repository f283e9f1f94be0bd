"""Every named parameter of the engine, defined once.

Each parameter has a default, a unit, an allowed range and a source: "paper" (a number
the paper fixes) or "choice" (our decision where the paper is silent; see SPEC.md).
The web page and the CLI read this table instead of repeating it.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from ..errors import FieldError


@dataclass(frozen=True)
class Param:
    name: str
    default: float
    unit: str
    lo: float
    hi: float
    source: str  # "paper" | "choice"
    doc: str
    integer: bool = False
    group: str = "environment"

    @property
    def allowed(self) -> str:
        """The allowed values in words, e.g. "a number in [1000, 20000] N/m"."""
        kind = "an integer" if self.integer else "a number"
        return f"{kind} in [{self.lo:g}, {self.hi:g}]" + (f" {self.unit}" if self.unit != "1" else "")

    def check(self, value, field: str | None = None) -> float | int:
        """Return `value` converted, or raise ParamError naming `field` (default: the
        parameter's name) and the range. Numeric strings pass (CLI flags are text)."""
        try:
            v = float(value)
        except (TypeError, ValueError):
            raise ParamError(field or self.name, self.allowed, value) from None
        if not math.isfinite(v) or not (self.lo <= v <= self.hi) or (self.integer and v != int(v)):
            raise ParamError(field or self.name, self.allowed, value)
        return int(v) if self.integer else v


class ParamError(FieldError):
    """A parameter value outside its allowed range (a FieldError: .field, .allowed, .got)."""


_P = Param
PARAMS: dict[str, Param] = {
    p.name: p
    for p in [
        # water and body
        _P("rho", 1000.0, "kg/m^3", 500.0, 2000.0, "paper", "water density", group="water"),
        _P("g", 9.81, "m/s^2", 0.0, 30.0, "choice", "gravitational acceleration", group="water"),
        _P(
            "fish_density",
            1000.0,
            "kg/m^3",
            500.0,
            2000.0,
            "paper",
            "density of every body; equal to water density, gravity and buoyancy cancel",
            group="body",
        ),
        _P(
            "water",
            1.0,
            "on/off",
            0.0,
            1.0,
            "choice",
            "1: drag on; 0: no drag (vacuum-like test mode)",
            integer=True,
            group="water",
        ),
        _P("c_axial", 0.2, "1", 0.0, 5.0, "choice", "drag coefficient along the body (exposed frontal area)", group="water"),
        _P("c_lateral", 1.2, "1", 0.0, 5.0, "choice", "drag coefficient side-on (side area)", group="water"),
        _P("c_heave", 1.2, "1", 0.0, 5.0, "choice", "drag coefficient of vertical (depth) motion, top area", group="water"),
        _P(
            "strips",
            4,
            "per body",
            1,
            16,
            "choice",
            "drag strips along each body (captures rotation)",
            integer=True,
            group="water",
        ),
        # springs
        _P("k", 5000.0, "N/m", 1000.0, 20000.0, "paper", "spring stiffness (experiment 1)", group="springs"),
        _P("b", 0.1, "N*s/m", 0.0, 200.0, "paper", "spring viscosity (experiment 1)", group="springs"),
        _P("sigma", 0.15, "1", 0.0, 0.5, "paper", "maximum relative change of a spring's natural length", group="springs"),
        _P(
            "attach_u",
            0.5,
            "1",
            0.0,
            1.0,
            "choice",
            "default attachment: fraction of body length from its front",
            group="springs",
        ),
        _P(
            "attach_v",
            1.0,
            "1",
            -1.0,
            1.0,
            "choice",
            "default attachment: fraction of half-width (left spring +v)",
            group="springs",
        ),
        # joints
        _P("joint_limit_deg", 60.0, "deg", 1.0, 90.0, "paper", "hinge angle limit (+-)", group="body"),
        _P(
            "limit_stiffness",
            1.0e6,
            "N*m/rad",
            1.0e3,
            1.0e7,
            "choice",
            "stiffness of the one-sided joint-limit spring (integrated implicitly)",
            group="body",
        ),
        _P(
            "limit_damping",
            2.0e3,
            "N*m*s/rad",
            0.0,
            1.0e6,
            "choice",
            "damping of the joint-limit spring while a joint is past its limit",
            group="body",
        ),
        # sensing and goals
        _P("eye_angle_deg", 30.0, "deg", 0.0, 90.0, "choice", "vision vectors at +- this angle from the head axis", group="task"),
        _P("goal_distance", 10.0, "m", 1.0, 100.0, "paper", "distance of each goal from the start centre of mass", group="task"),
        _P(
            "goal_radius",
            0.5,
            "m",
            0.01,
            5.0,
            "choice",
            "the goal counts as reached when the head tip is this close",
            group="task",
        ),
        # time
        _P("dt", 1.0 / 60.0, "s", 1.0 / 1000.0, 0.1, "paper", "control step (the network acts once per step)", group="time"),
        _P("steps", 300, "steps", 1, 100000, "paper", "control steps per trial (300 = 5 s)", integer=True, group="time"),
        _P(
            "substeps",
            4,
            "per step",
            1,
            256,
            "choice",
            "integrator sub-steps inside one control step",
            integer=True,
            group="time",
        ),
        _P(
            "integrator",
            2,
            "1",
            1,
            2,
            "choice",
            "1: semi-implicit Euler; 2: leapfrog (velocities at half sub-steps, extrapolated by half "
            "a sub-step for the velocity-dependent forces; second order between joint-limit contacts)",
            integer=True,
            group="time",
        ),
        _P(
            "max_speed",
            50.0,
            "m/s",
            1.0,
            1.0e4,
            "choice",
            "guard: a body faster than this (or NaN/inf) flags the fish as diverged; fitness 0",
            group="time",
        ),
    ]
}


@dataclass(frozen=True)
class Solver:
    """A named set of the time parameters: how the engine integrates one control step."""

    name: str
    params: dict
    source: str  # "choice": the paper names its engine (PhysX), not its step
    doc: str


SOLVERS: dict[str, Solver] = {
    s.name: s
    for s in [
        Solver(
            "default",
            {"substeps": 4, "integrator": 2},
            "choice",
            "leapfrog, 4 sub-steps per 1/60 s control step: the engine's defaults (docs/choices.md)",
        ),
        Solver(
            "physx-like",
            {"substeps": 1, "integrator": 1},
            "choice",
            "the paper's solver as we read it (PhysX): semi-implicit Euler, one step per 1/60 s "
            "control step, joint limits and yaw drag as in the default; research only "
            "(docs/results-why.md: it goes unstable above about k = 8 000 N/m)",
        ),
    ]
}


def solver_params(name: str) -> dict:
    """The parameters of the named solver preset, or ParamError listing the names."""
    if name not in SOLVERS:
        raise ParamError("solver", f"one of {', '.join(SOLVERS)}", name)
    return dict(SOLVERS[name].params)


def solver_name(params: dict) -> str:
    """The preset a parameter set's time parameters match ("default", "physx-like"), or
    "substeps S, integrator I" for any other mix; missing names take their defaults."""
    have = {k: params.get(k, PARAMS[k].default) for k in ("substeps", "integrator")}
    for s in SOLVERS.values():
        if all(float(have[k]) == float(v) for k, v in s.params.items()):
            return s.name
    return f"substeps {have['substeps']:g}, integrator {have['integrator']:g}"


def solvers_json() -> list[dict]:
    """The solver presets as plain JSON-able dicts (the web page, `pysim model`)."""
    return [asdict(s) for s in SOLVERS.values()]


def make_params(overrides: dict | None = None, **kw) -> dict:
    """Defaults with `overrides` applied; every value checked against its range.

    Unknown names raise ParamError listing the known ones.
    """
    out = {name: p.default for name, p in PARAMS.items()}
    for name, value in {**(overrides or {}), **kw}.items():
        if name not in PARAMS:
            raise ParamError(
                name,
                f"a known parameter: {', '.join(PARAMS)}",
                name,
                message=f"unknown parameter {name!r}; known: {', '.join(PARAMS)}",
            )
        out[name] = PARAMS[name].check(value)
    return out


def params_json() -> list[dict]:
    """The parameter table as plain JSON-able dicts (for the web page and `pysim model`)."""
    return [asdict(p) for p in PARAMS.values()]
