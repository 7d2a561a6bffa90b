"""Malformed and out-of-range specs: each gives one exact line naming file and field, exit 2."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.conftest import DECKS

GOOD = (DECKS / "fall.yaml").read_text()


def _spec(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "spec.yaml"
    path.write_text(text)
    (tmp_path / "fall.in.j2").write_text((DECKS / "fall.in.j2").read_text())
    return path


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("name: x\ntest: deck\n  bad: [1,\n", "malformed YAML at line 3, column 6: "),
        ("- just\n- a list\n", "expected a mapping of fields at the top level"),
        (GOOD.replace("name: fall", "name: Fall Test"),
         "name: expected a name (letters, digits, _; starting with a letter), got 'Fall Test'"),
        (GOOD.replace("friction: {low: 0.2, high: 0.8}", "friction: {low: 0.8, high: 0.2}"),
         "factors.friction: low (0.8) must be below high (0.2)"),
        (GOOD.replace("friction: {low: 0.2, high: 0.8}", "friction: {low: abc, high: 0.8}"),
         "factors.friction.low: expected a number, got 'abc'"),
        (GOOD.replace("timeout_s: 120", "timeout_s: -5"),
         "run.timeout_s: Input should be greater than 0"),
        (GOOD.replace("design: {type: full", "design: {type: cube"),
         "design.type: Input should be 'single', 'points', 'full', 'pb', 'ccd' or 'bbd'"),
        (GOOD + "colour: blue\n", "colour: unknown field"),
        (GOOD.replace("friction: {low: 0.2, high: 0.8}", "friction: {low: 0.2, high: 1.5}"),
         "factors.friction: 1.5 is above the allowed maximum 1.0 (run 2)"),
        (GOOD.replace("factors:", "fixed: {gravity: 9.81}\nfactors:"),
         "fixed.gravity: not a parameter of test 'deck'"),
        (GOOD.replace("template: fall.in.j2", "template: nowhere.in.j2"),
         "template: "),
    ],
)
def test_bad_spec_one_line_exit_2(tmp_path: Path, cli, text: str, expected: str) -> None:
    spec = _spec(tmp_path, text)
    done = cli("run", str(spec), "--dry-run", "--out", str(tmp_path / "out"))
    assert done.returncode == 2, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1, done.stderr
    assert lines[0].startswith(f"ricecal: error: {spec}: ")
    assert expected in lines[0]
    assert "Traceback" not in done.stderr


def test_missing_spec_file(tmp_path: Path, cli) -> None:
    done = cli("run", str(tmp_path / "absent.yaml"))
    assert done.returncode == 2
    assert done.stderr.strip() == f"ricecal: error: {tmp_path / 'absent.yaml'}: spec file not found"


def test_good_spec_dry_run_plans_without_running(tmp_path: Path, cli) -> None:
    spec = _spec(tmp_path, GOOD)
    done = cli("run", str(spec), "--dry-run", "--out", str(tmp_path / "out"))
    assert done.returncode == 0, done.stderr
    assert "2 runs planned" in done.stdout
    decks = sorted((tmp_path / "out" / "runs").glob("*/in.liggghts"))
    assert len(decks) == 2
    assert not list((tmp_path / "out" / "runs").glob("*/log.liggghts"))
    frictions = sorted(d.read_text().split("coefficientFriction peratomtypepair 1 ")[1].split()[0]
                       for d in decks)
    assert frictions == ["0.2", "0.8"]
