"""The protocol every physical test (stacking, shear, belt, plain deck) follows."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Literal, Protocol

from ricecal.errors import RicecalError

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


def with_defaults(test: str, parameters: Mapping[str, Parameter],
                  params: Mapping[str, Value]) -> dict[str, Value]:
    """Every parameter's value: the given ones over the defaults; unknown names are errors."""
    unknown = set(params) - set(parameters)
    if unknown:
        raise RicecalError(f"{test}: unknown parameter(s) {', '.join(sorted(unknown))}")
    return {**{k: p.default for k, p in parameters.items()}, **params}


def youngs_modulus(shear_modulus: float, poisson: float) -> float:
    """Young's modulus from shear modulus and Poisson ratio: E = 2 G (1 + nu)."""
    return 2.0 * shear_modulus * (1.0 + poisson)


class PhysicalTest(Protocol):
    """A test the campaign can run without knowing which one it is.

    Optional members: ``report_artifacts(run_dir, dest, target)`` (figures for a report),
    ``censored_flag`` (a response that is 1 when the main response is a convention, not a
    measurement; such runs stay out of scatter estimates) and ``unused(params)`` (the
    parameters the deck ignores for those values, each with why; a spec may not set them)
    and ``engine_for(params)`` (the engine of one run, when it depends on its values; else
    ``engine`` runs every run).
    """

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
