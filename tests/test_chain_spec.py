"""Chain specs: validation errors and the surface-range rule, checked by hand."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from ricecal.chain.spec import AscentStage, SurfaceStage, VerifyStage, load_chain
from ricecal.chain.stages import AscentResult, ScreenResult, surface_ranges
from ricecal.errors import RicecalError
from ricecal.spec import FactorSpec, read_spec_yaml

MINIMAL = """name: c
test: stacking
response: angle_deg
target: 41.41
surface:
  factors: {mu_seed_seed: {low: 0.46, high: 0.66}, rr_seed_seed: {low: 0.049, high: 0.091}}
"""


def _load(tmp_path: Path, text: str):
    path = tmp_path / "chain.yaml"
    path.write_text(text)
    return load_chain(path), path


def test_minimal_chain_is_valid(tmp_path: Path) -> None:
    spec, _ = _load(tmp_path, MINIMAL)
    assert spec.case_list()[0][0] == "c"
    assert spec.case_list()[0][1].target == 41.41


@pytest.mark.parametrize(("change", "message"), [
    (("target: 41.41\n", ""),
     "(top level): give either 'target', 'measured' or 'cases' (each with its own target)"),
    (("surface:\n", "ascent: {steps: 3}\nsurface:\n"),
     "(top level): 'ascent' needs a 'screen' to give it a direction"),
    (("target: 41.41", "target: forty"), "target: expected a number, got 'forty'"),
    (("low: 0.46, high: 0.66", "low: 0.66, high: 0.46"),
     "surface.factors.mu_seed_seed: low (0.66) must be below high (0.46)"),
])
def test_bad_chain_names_the_field(tmp_path: Path, change: tuple[str, str], message: str) -> None:
    with pytest.raises(RicecalError) as caught:
        _load(tmp_path, MINIMAL.replace(*change))
    assert str(caught.value) == f"{tmp_path / 'chain.yaml'}: {message}"


def test_surface_ranges_follow_the_ascent_and_respect_limits() -> None:
    screen = ScreenResult(pd.DataFrame(), ["a", "b"], {"a": (0.4, 0.6), "b": (0.0, 0.1)}, 30.0)
    ascent = AscentResult(pd.DataFrame(), {"a": 0.9, "b": 0.05}, 40.0, {"a": 0.05, "b": 0.001})
    stage = SurfaceStage(design={"type": "ccd", "center": 3, "alpha": "rotatable"})
    limits = {"a": FactorSpec(low=0.1, high=0.95)}
    ranges = surface_ranges(stage, screen, ascent, limits)
    alpha = 2 ** 0.5  # rotatable CCD, 2 factors
    # a: half = one step (0.05); the axial point 0.9 + alpha*0.05 = 0.9707 > 0.95, so the centre
    # moves down to 0.95 - alpha*0.05.
    centre_a = 0.95 - alpha * 0.05
    assert ranges["a"] == pytest.approx((centre_a - 0.05, centre_a + 0.05))
    # b: one step (0.001) is below a tenth of the screen half-range (0.005), which is used.
    assert ranges["b"] == pytest.approx((0.045, 0.055))


def test_given_surface_ranges_win() -> None:
    stage = SurfaceStage(factors={"a": {"low": 1, "high": 2}})
    assert surface_ranges(stage, None, None, {}) == {"a": (1.0, 2.0)}


def test_ascent_limits_validated() -> None:
    with pytest.raises(ValueError, match="must be below"):
        AscentStage(limits={"a": {"low": 2, "high": 1}})


def test_screen_side_of_target_is_known_only_when_every_run_lies_on_it() -> None:
    """The ascent trusts the screen for its direction only when all runs lay on one side."""
    def screen(low: float, high: float) -> ScreenResult:
        return ScreenResult(pd.DataFrame(), ["a"], {"a": (0.4, 0.6)}, (low + high) / 2,
                            (low, high))
    assert screen(28.0, 39.0).side_of(41.41) == -1  # all below: climb
    assert screen(43.0, 90.0).side_of(41.41) == 1  # all above: descend
    assert screen(30.0, 90.0).side_of(41.41) == 0  # straddles (a jammed bed at 90): ask a run
    assert screen(float("nan"), float("nan")).side_of(41.41) == 0


@pytest.mark.parametrize(("angles", "side"), [
    # 12 runs straddling 41.41: mean 34.5, SD 5.21, SE 1.51, 6.9 below: climb
    ([26, 28, 30, 31, 33, 34, 35, 36, 38, 39, 41, 43], -1),
    # the same with one jammed bed at 90: mean 38.4, SD 16.8, SE 4.9: not clear, ask a run
    ([26, 28, 30, 31, 33, 34, 35, 36, 38, 39, 41, 90], 0),
    # mean 40.0, SE 1.06: 1.41 below is inside two standard errors
    ([36.5, 43.5] * 6, 0),
])
def test_screen_side_from_its_mean_when_runs_straddle(angles: list[float], side: int) -> None:
    """A balanced screen's mean estimates its centre with SE = SD / sqrt(n) (numbers above
    worked by hand); two standard errors off the target fix the direction."""
    a = np.array(angles, dtype=float)
    se = a.std(ddof=1) / len(a) ** 0.5
    result = ScreenResult(pd.DataFrame(), ["a"], {"a": (0.4, 0.6)}, float(a.mean()),
                          (float(a.min()), float(a.max())), float(se))
    assert result.side_of(41.41) == side


def test_quick_verification_count() -> None:
    """``--quick`` uses ``quick_replicates`` when given, else the full count."""
    assert VerifyStage(replicates=10, quick_replicates=6).count(quick=True) == 6
    assert VerifyStage(replicates=10, quick_replicates=6).count(quick=False) == 10
    assert VerifyStage(replicates=10).count(quick=True) == 10


def test_extends_merges_mappings_and_replaces_the_rest(tmp_path: Path) -> None:
    (tmp_path / "base.yaml").write_text(
        "name: base\ntest: stacking\nfixed: {n_seeds: 600, seed_rows: 1}\nlist: [1, 2]\n")
    (tmp_path / "child.yaml").write_text(
        "extends: base.yaml\nname: child\nfixed: {n_seeds: 1000}\nlist: [3]\n")
    assert read_spec_yaml(tmp_path / "child.yaml") == {
        "name": "child", "test": "stacking", "fixed": {"n_seeds": 1000, "seed_rows": 1},
        "list": [3]}


@pytest.mark.parametrize(("text", "message"), [
    ("extends: missing.yaml\n", "missing.yaml: spec file not found"),
    ("extends: 3\n", "extends: must be the name of a spec file"),
    ("extends: loop.yaml\n", "extends itself"),
])
def test_bad_extends_is_one_line_naming_it(tmp_path: Path, text: str, message: str) -> None:
    (tmp_path / "loop.yaml").write_text(text)
    with pytest.raises(RicecalError, match=message):
        load_chain(tmp_path / "loop.yaml")
