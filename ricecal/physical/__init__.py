"""Physical tests: each knows its deck template, its input files and its responses."""

from __future__ import annotations

import importlib
from pathlib import Path

from ricecal.errors import RicecalError
from ricecal.physical.base import Parameter, PhysicalTest, Value
from ricecal.spec import CampaignSpec

BUILT_IN = {
    "stacking": ("ricecal.physical.stacking", "StackingTest"),
    "shear": ("ricecal.physical.shear", "ShearTest"),
    "belt": ("ricecal.physical.belt", "BeltTest"),
}

__all__ = ["BUILT_IN", "Parameter", "PhysicalTest", "Value", "make_named_test", "make_test"]


def make_test(spec: CampaignSpec, spec_dir: Path) -> PhysicalTest:
    """The test a spec names: a built-in one, or ``deck`` with the spec's own template."""
    if spec.test == "deck":
        from ricecal.physical.deck import DeckTest

        template = (spec_dir / str(spec.template)).resolve()
        if not template.is_file():
            raise RicecalError(f"template: {template}: file not found")
        files = tuple((spec_dir / name).resolve() for name in spec.files)
        for index, path in enumerate(files):
            if not path.is_file():
                raise RicecalError(f"files.{index}: {path}: file not found")
        return DeckTest(template, spec.parameters, spec.responses, files)
    return make_named_test(spec.test)


def make_named_test(name: str) -> PhysicalTest:
    """A built-in test by name."""
    if name not in BUILT_IN:
        known = ", ".join(["deck", *BUILT_IN])
        raise RicecalError(f"test: unknown test {name!r} (expected one of {known})")
    module_name, class_name = BUILT_IN[name]
    try:
        module = importlib.import_module(module_name)
    except ModuleNotFoundError as error:
        if error.name != module_name:
            raise
        raise RicecalError(f"test: {name!r} is not available in this version") from None
    return getattr(module, class_name)()
