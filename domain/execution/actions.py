"""Symbolic actions of the tea domain (pddl/tea/domain.pddl) as typed values, parsed from an
ActionCommand's name and symbol arguments (never coordinates)."""

from __future__ import annotations

from dataclasses import dataclass

from domain.execution.errors import UnknownAction

ARM_SIDES: dict[str, str] = {"larm": "left", "rarm": "right"}
"""PDDL arm symbols → robot sides (the grounding's convention)."""


@dataclass(frozen=True)
class ReachGrasp:
    """Reach the item on the support with the arm's hand and close the gripper on it."""

    arm: str
    item: str
    support: str


@dataclass(frozen=True)
class Pick:
    """Lift the held item off its support."""

    arm: str
    item: str
    support: str


@dataclass(frozen=True)
class ReachPut:
    """Put the held item down on the support."""

    arm: str
    item: str
    support: str


@dataclass(frozen=True)
class Release:
    """Open the gripper and withdraw the hand."""

    arm: str
    item: str


@dataclass(frozen=True)
class Pour:
    """Pour from the item held by `pour_arm` into the item held by `hold_arm`."""

    pour_arm: str
    hold_arm: str
    from_item: str
    to_item: str


SymbolicAction = ReachGrasp | Pick | ReachPut | Release | Pour

_SHAPES: dict[str, tuple[type, tuple[str, ...]]] = {
    "reach_grasp": (ReachGrasp, ("arm", "item", "support")),
    "pick": (Pick, ("arm", "item", "support")),
    "reach_put": (ReachPut, ("arm", "item", "support")),
    "release": (Release, ("arm", "item")),
    "pour": (Pour, ("arm", "arm", "item", "item")),
}


def parse_action(name: str, args: tuple[str, ...] | list[str], items: frozenset[str] | set[str],
                 supports: frozenset[str] | set[str]) -> SymbolicAction:
    """The typed action for `name(args)`; raises UnknownAction naming the fault."""
    if name not in _SHAPES:
        raise UnknownAction(f"unknown action {name!r}; the executor knows {', '.join(sorted(_SHAPES))}")
    cls, kinds = _SHAPES[name]
    args = tuple(args)
    if len(args) != len(kinds):
        raise UnknownAction(f"action {name} takes {len(kinds)} arguments ({', '.join(kinds)}), got {len(args)}: {args}")
    known = {"arm": set(ARM_SIDES), "item": set(items), "support": set(supports)}
    for value, kind in zip(args, kinds, strict=True):
        if value not in known[kind]:
            raise UnknownAction(f"action {name}: {value!r} is not a known {kind} (known: {', '.join(sorted(known[kind]))})")
    if name == "pour" and args[0] == args[1]:
        raise UnknownAction(f"pour needs two different arms, got {args[0]!r} twice")
    return cls(*args)
