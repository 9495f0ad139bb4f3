"""Quality-time tables as plain data: entries (parameters, time, quality), the monotone frontier, JSON/CSV text.

The frontier keeps, in order of time, each entry whose quality exceeds that of every faster entry
(thesis 7.2.1, Fig. 7.4: only monotone-increasing combinations are usable by the scheduler).
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

from domain.motion_quality.errors import MotionQualityInputError


@dataclass(frozen=True)
class QualityTimeEntry:
    """One parameter combination: its parameters, time [s] and quality [0, 1]."""

    params: Mapping[str, float | int]
    time_s: float
    quality: float
    feasible: bool = True

    def __post_init__(self) -> None:
        if not (math.isfinite(self.time_s) and self.time_s >= 0):
            raise MotionQualityInputError(f"QualityTimeEntry.time_s must be finite and >= 0, got {self.time_s}")
        if not (math.isfinite(self.quality) and -1e-9 <= self.quality <= 1 + 1e-9):
            raise MotionQualityInputError(f"QualityTimeEntry.quality must be in [0, 1], got {self.quality}")
        object.__setattr__(self, "params", dict(self.params))


def monotone_frontier(entries: Sequence[QualityTimeEntry]) -> tuple[QualityTimeEntry, ...]:
    """Entries sorted by time, keeping each one whose quality beats every faster entry's."""
    kept: list[QualityTimeEntry] = []
    best = -math.inf
    for e in sorted(entries, key=lambda e: (e.time_s, -e.quality)):
        if e.feasible and e.quality > best:
            kept.append(e)
            best = e.quality
    return tuple(kept)


@dataclass(frozen=True)
class QualityTimeTable:
    """A measured table for one element (e.g. 'M:door' or 'E:door'), with its monotone frontier."""

    element: str
    entries: tuple[QualityTimeEntry, ...]
    frontier: tuple[QualityTimeEntry, ...] = field(default=())
    notes: str = ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "frontier", monotone_frontier(self.entries))

    def to_dict(self) -> dict:
        """Plain data (JSON-ready): element, notes, entries, and frontier as entry indices."""
        index = {id(e): k for k, e in enumerate(self.entries)}
        return {
            "element": self.element,
            "notes": self.notes,
            "entries": [
                {"params": dict(e.params), "time_s": e.time_s, "quality": e.quality, "feasible": e.feasible}
                for e in self.entries
            ],
            "frontier": [index[id(e)] for e in self.frontier],
        }

    @staticmethod
    def from_dict(data: Mapping) -> QualityTimeTable:
        """Inverse of `to_dict` (the frontier is recomputed)."""
        try:
            entries = tuple(
                QualityTimeEntry(
                    params=e["params"], time_s=float(e["time_s"]), quality=float(e["quality"]),
                    feasible=bool(e.get("feasible", True)),
                )
                for e in data["entries"]
            )
            return QualityTimeTable(element=str(data["element"]), entries=entries, notes=str(data.get("notes", "")))
        except (KeyError, TypeError) as err:
            raise MotionQualityInputError(f"malformed quality-time table: missing or bad {err}") from err

    def to_csv(self) -> str:
        """CSV text: one row per entry, parameter columns then time_s, quality, feasible, on_frontier."""
        names = sorted({k for e in self.entries for k in e.params})
        frontier = {id(e) for e in self.frontier}
        out = io.StringIO()
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow([*names, "time_s", "quality", "feasible", "on_frontier"])
        for e in self.entries:
            writer.writerow(
                [*(e.params.get(n, "") for n in names), f"{e.time_s:.6g}", f"{e.quality:.6g}", int(e.feasible), int(id(e) in frontier)]
            )
        return out.getvalue()
