"""The calibration-chain spec (YAML), validated like the campaign spec."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal

from pydantic import Field, model_validator

from ricecal.spec import (
    DesignSpec,
    FactorSpec,
    Name,
    Number,
    RunSettings,
    Value,
    _Model,
    parse_model,
    read_yaml,
)


class ScreenStage(_Model):
    """Plackett-Burman screen: which factors move the response in this model."""

    factors: dict[Name, FactorSpec]
    design: DesignSpec = DesignSpec(type="pb")
    alpha: Annotated[float, Field(gt=0, lt=1)] = 0.10
    max_factors: Annotated[int, Field(ge=1, le=6)] = 2
    replicates: Annotated[int, Field(ge=1, le=10)] = 1

    @model_validator(mode="after")
    def _pb(self) -> ScreenStage:
        if self.design.type != "pb":
            raise ValueError("the screen's design must be of type 'pb'")
        if len(self.factors) < 2:
            raise ValueError("a screen needs at least 2 factors")
        return self


class AscentStage(_Model):
    """Steepest ascent (or descent) toward the target from the screen's first-order fit."""

    steps: Annotated[int, Field(ge=1, le=20)] = 5
    base_step: Annotated[float, Field(gt=0)] | None = None
    limits: dict[Name, FactorSpec] = {}
    replicates: Annotated[int, Field(ge=1, le=10)] = 1


class SurfaceStage(_Model):
    """Response-surface design around the ascent's best point (or over given ranges)."""

    factors: dict[Name, FactorSpec] | None = None
    design: DesignSpec = DesignSpec(type="ccd", center=3)
    model: Literal["linear", "interaction", "quadratic"] = "quadratic"
    alpha: Annotated[float, Field(gt=0, lt=1)] = 0.05
    reduce: Literal["hierarchical", "backward", "none"] = "hierarchical"
    pick: Literal["center", "reference", "desirability"] = "center"
    reference: dict[Name, Number] | None = None

    @model_validator(mode="after")
    def _rsm(self) -> SurfaceStage:
        if self.design.type not in ("ccd", "bbd", "full"):
            raise ValueError("the surface design must be 'ccd', 'bbd' or 'full'")
        if self.pick == "reference" and not self.reference:
            raise ValueError("pick 'reference' needs 'reference'")
        return self


class SweepStage(_Model):
    """One-factor-at-a-time pre-tests (the paper's single-factor tests); informational."""

    values: dict[Name, list[Number]]


class VerifyStage(_Model):
    """Runs at the solution with fresh random seeds."""

    replicates: Annotated[int, Field(ge=1, le=20)] = 2
    tolerance: Annotated[float, Field(gt=0, lt=1)] = 0.02


class CaseSpec(_Model):
    """One calibration target (e.g. one seed state) with its own fixed values."""

    target: Number
    fixed: dict[Name, Value] = {}
    target_source: str = ""


class ChainSpec(_Model):
    """A whole calibration: the test, the measured target(s) and the stages."""

    name: Name
    test: Name
    response: Name
    target_key: Name = "target"
    target: Number | None = None
    target_source: str = ""
    cases: dict[Name, CaseSpec] = {}
    fixed: dict[Name, Value] = {}
    quick: dict[Name, Value] = {}
    run: RunSettings = RunSettings()
    output: str | None = None
    sweeps: SweepStage | None = None
    screen: ScreenStage | None = None
    ascent: AscentStage | None = None
    surface: SurfaceStage
    verify: VerifyStage = VerifyStage()
    paper: dict[Name, Number] = {}

    @model_validator(mode="after")
    def _targets(self) -> ChainSpec:
        if (self.target is None) == (not self.cases):
            raise ValueError("give either 'target' or 'cases' (each with its own target)")
        if self.ascent is not None and self.screen is None:
            raise ValueError("'ascent' needs a 'screen' to give it a direction")
        if self.screen is None and self.surface.factors is None:
            raise ValueError("without a screen, 'surface.factors' must give the ranges")
        return self

    def case_list(self) -> list[tuple[str, CaseSpec]]:
        """The cases to calibrate; a single target is one case named after the chain."""
        if self.cases:
            return list(self.cases.items())
        return [(self.name, CaseSpec(target=self.target, target_source=self.target_source))]


def load_chain(path: str | Path) -> ChainSpec:
    """Read and validate a chain spec YAML file."""
    return parse_model(ChainSpec, read_yaml(path), str(path))
