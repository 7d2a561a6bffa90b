"""No user text reaches a deck: LIGGGHTS would run a `shell` line."""

from __future__ import annotations

from pathlib import Path

import pytest

from ricecal.errors import RicecalError
from ricecal.physical.base import Parameter
from ricecal.render import render_deck
from tests.conftest import DECKS

FALL = (DECKS / "fall.yaml").read_text()
PAYLOAD = "0.5\nshell touch PWNED"


def _spec(tmp_path: Path, text: str) -> Path:
    (tmp_path / "fall.in.j2").write_text((DECKS / "fall.in.j2").read_text())
    path = tmp_path / "spec.yaml"
    path.write_text(text)
    return path


def test_text_value_in_spec_is_refused_before_rendering(tmp_path: Path, cli) -> None:
    spec = _spec(tmp_path, FALL.replace("factors:", 'fixed: {restitution: "0.5\\nshell touch '
                                                   'PWNED"}\nfactors:'))
    done = cli("run", str(spec), "--out", str(tmp_path / "out"), "--no-progress")
    assert done.returncode == 2
    assert done.stderr.strip() == (
        f"ricecal: error: {spec}: fixed.restitution: expected a finite number or a plain word "
        "(letters, digits, _ . + -; no spaces, quotes or newlines), got '0.5\\nshell touch PWNED'")
    assert not (tmp_path / "out").exists()
    assert not list(tmp_path.rglob("PWNED"))


def test_plain_word_for_a_numeric_parameter_is_refused(tmp_path: Path, cli) -> None:
    spec = _spec(tmp_path, FALL.replace("factors:", "fixed: {restitution: shell}\nfactors:"))
    done = cli("run", str(spec), "--out", str(tmp_path / "out"), "--no-progress")
    assert done.returncode == 2
    assert done.stderr.strip() == (f"ricecal: error: {spec}: fixed.restitution: expected a "
                                   "number, got text 'shell' (run 1)")


def test_injected_choice_declaration_is_refused(tmp_path: Path, cli) -> None:
    spec = _spec(tmp_path, FALL.replace(
        "parameters:", 'parameters:\n  mode: {default: a, choices: ["a", "b\\nshell ls"]}'))
    done = cli("run", str(spec), "--dry-run", "--out", str(tmp_path / "out"))
    assert done.returncode == 2
    assert "parameters.mode.choices.1: expected a finite number or a plain word" in done.stderr


@pytest.mark.parametrize("value", [PAYLOAD, "1e3; shell ls", float("nan"), float("inf"), True])
def test_renderer_refuses_everything_but_finite_numbers(value: object) -> None:
    parameters = {"x": Parameter("x", 1.0, 0.0, 1e6)}
    with pytest.raises(RicecalError, match=r"^x: expected"):
        render_deck(DECKS / "hang.in.j2", {"x": value}, parameters)


def test_renderer_accepts_declared_word_only() -> None:
    parameters = {"mesh_name": Parameter("mesh_name", "a", choices=("absent_mesh",))}
    deck = render_deck(DECKS / "crash.in.j2", {"mesh_name": "absent_mesh"}, parameters)
    assert "file absent_mesh.stl" in deck
    with pytest.raises(RicecalError, match="^mesh_name: expected one of absent_mesh"):
        render_deck(DECKS / "crash.in.j2", {"mesh_name": "other"}, parameters)


def test_undefined_template_variable_is_an_error() -> None:
    with pytest.raises(RicecalError, match="'dt' is undefined"):
        render_deck(DECKS / "hang.in.j2", {}, {})
