"""Ground atoms and literals of the symbolic state, e.g. (on plastic_bottle table)."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass


@dataclass(frozen=True, order=True)
class Atom:
    """A ground predicate: name and object arguments, written "(on plastic_bottle table)"."""

    predicate: str
    args: tuple[str, ...] = ()

    def __str__(self) -> str:
        return f"({' '.join((self.predicate, *self.args))})"


@dataclass(frozen=True, order=True)
class Literal:
    """An atom that must be true (positive) or false (negative)."""

    atom: Atom
    positive: bool = True

    def holds(self, state: frozenset[Atom]) -> bool:
        """True when the literal is satisfied by a closed-world state (the set of true atoms)."""
        return (self.atom in state) == self.positive

    def __str__(self) -> str:
        return str(self.atom) if self.positive else f"(not {self.atom})"


def parse_atom(text: str) -> Atom:
    """"(on plastic_bottle table)" → Atom("on", ("plastic_bottle", "table"))."""
    name, *args = text.strip().strip("()").split()
    return Atom(name, tuple(args))


def violated(literals: Iterable[Literal], state: frozenset[Atom]) -> tuple[Literal, ...]:
    """The literals of `literals` that `state` does not satisfy, in order."""
    return tuple(lit for lit in literals if not lit.holds(state))
