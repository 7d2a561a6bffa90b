"""Shared test helpers: paths and the CLI as a user runs it."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DECKS = ROOT / "tests" / "decks"


def run_cli(*args: str, cwd: Path | None = None,
            timeout: float = 600) -> subprocess.CompletedProcess:
    """Run the ``ricecal`` console script as a user would."""
    command = [str(Path(sys.executable).parent / "ricecal"), *args]
    return subprocess.run(command, capture_output=True, text=True, cwd=cwd, timeout=timeout)


@pytest.fixture
def cli():
    """The ``ricecal`` command line, returning the completed process."""
    return run_cli
