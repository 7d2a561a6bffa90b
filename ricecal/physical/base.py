"""The protocol every physical test (stacking, shear, belt, plain deck) follows."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Literal, Protocol

Value = float | int | str
Engine = Literal["liggghts", "bond"]


@dataclass(frozen=True)
class Parameter:
    """A deck parameter: its default and what values it may take.

    Numbers are checked against ``[low, high]``; words (``choices``) against the list.
    """

    name: str
    default: Value
    low: float | None = None
    high: float | None = None
    choices: tuple[str, ...] | None = None
    integer: bool = False
    doc: str = ""


class PhysicalTest(Protocol):
    """A test the campaign can run without knowing which one it is."""

    name: str
    template: str
    engine: Engine

    def parameters(self) -> Mapping[str, Parameter]:
        """All deck parameters with defaults and ranges."""
        ...

    def prepare(self, params: Mapping[str, Value], run_dir: Path) -> None:
        """Write the geometry and data files the deck reads into ``run_dir``."""
        ...

    def responses(self, run_dir: Path) -> dict[str, float]:
        """Responses (angle, force, damage rate, ...) from a finished run folder."""
        ...
