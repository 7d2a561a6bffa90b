"""LIGGGHTS/LAMMPS ``dump custom`` text files: every timestep, or just the last one."""

from __future__ import annotations

import io
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from ricecal.errors import RicecalError


@dataclass(frozen=True)
class DumpFrame:
    """One timestep of a custom dump."""

    timestep: int
    box: np.ndarray  # (3, 2): lo, hi per axis (first two columns of the bounds lines)
    atoms: pd.DataFrame  # one row per atom, columns as named by ``ITEM: ATOMS``


def _frame_at(lines: list[str], start: int, path: Path) -> tuple[DumpFrame, int]:
    """Parse the frame starting at ``lines[start]``; return it and the index after it."""
    try:
        timestep = int(lines[start + 1].split()[0])
        if not lines[start + 2].startswith("ITEM: NUMBER OF ATOMS"):
            raise ValueError("expected ITEM: NUMBER OF ATOMS")
        count = int(lines[start + 3].split()[0])
        if not lines[start + 4].startswith("ITEM: BOX BOUNDS"):
            raise ValueError("expected ITEM: BOX BOUNDS")
        box = np.array([[float(v) for v in lines[start + 5 + k].split()[:2]] for k in range(3)])
        header = lines[start + 8]
        if not header.startswith("ITEM: ATOMS"):
            raise ValueError("expected ITEM: ATOMS")
        columns = header.split()[2:]
        body = lines[start + 9 : start + 9 + count]
        if len(body) < count:
            raise ValueError(f"frame has {len(body)} of {count} atom lines")
        if count:
            data = np.loadtxt(io.StringIO("".join(body)), ndmin=2)
            if data.shape[1] != len(columns):
                raise ValueError(f"{data.shape[1]} values per line, header has {len(columns)}")
        else:
            data = np.empty((0, len(columns)))
    except IndexError:
        raise RicecalError(f"{path}: malformed dump frame at line {start + 1}: file ends inside "
                           "the frame") from None
    except ValueError as error:
        raise RicecalError(f"{path}: malformed dump frame at line {start + 1}: {error}") from None
    atoms = pd.DataFrame(data, columns=columns)
    for name in ("id", "type", "mol", "id_multisphere"):
        if name in atoms:
            atoms[name] = atoms[name].astype(np.int64)
    return DumpFrame(timestep, box, atoms), start + 9 + count


def _read_lines(path: Path) -> list[str]:
    try:
        return Path(path).read_text().splitlines(keepends=True)
    except OSError as error:
        raise RicecalError(f"{path}: cannot read dump ({error.strerror})") from None


def iter_frames(path: str | Path) -> Iterator[DumpFrame]:
    """Yield every frame of a custom dump in file order."""
    path = Path(path)
    lines = _read_lines(path)
    index = 0
    while index < len(lines):
        if lines[index].startswith("ITEM: TIMESTEP"):
            frame, index = _frame_at(lines, index, path)
            yield frame
        else:
            index += 1


def read_frames(path: str | Path) -> list[DumpFrame]:
    """All frames of a custom dump."""
    return list(iter_frames(path))


def read_last_frame(path: str | Path) -> DumpFrame:
    """The last complete frame of a custom dump (a frame cut short by a crash is skipped)."""
    path = Path(path)
    lines = _read_lines(path)
    starts = [i for i, line in enumerate(lines) if line.startswith("ITEM: TIMESTEP")]
    for start in reversed(starts):
        try:
            return _frame_at(lines, start, path)[0]
        except RicecalError:
            continue
    raise RicecalError(f"{path}: no complete dump frame")
