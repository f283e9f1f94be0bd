"""The protocol's names are camelCase (web/src/protocol.ts); the engine's own dicts use
snake_case. These helpers rename a dict's keys at the boundary, leaving values alone."""

from __future__ import annotations

from ..arrays import JsonValue


def camel(name: str) -> str:
    """snake_case -> camelCase: "phase_lag_cycles" -> "phaseLagCycles"; "k" stays "k"."""
    head, *rest = name.split("_")
    return head + "".join(w[:1].upper() + w[1:] for w in rest)


def camel_keys(x: JsonValue) -> JsonValue:
    """`x` with every dict key (at any depth) in camelCase. For engine dicts whose keys are
    field names (describe_model, layout_json); not for dicts keyed by parameter names."""
    if isinstance(x, dict):
        return {camel(str(k)): camel_keys(v) for k, v in x.items()}
    if isinstance(x, list):
        return [camel_keys(v) for v in x]
    return x
