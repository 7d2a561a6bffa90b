"""``variable NAME equal VALUE`` lines of derived numbers that a test writes for its deck."""

from __future__ import annotations

from collections.abc import Mapping


def variable_lines(source: str, rows: Mapping[str, float | int], digits: int = 12) -> str:
    """The text of an include file defining each number as a LIGGGHTS equal-style variable."""
    lines = [f"# written by {source} (derived numbers)"]
    for name, value in rows.items():
        lines.append(f"variable {name} equal {value:.{digits}g}" if isinstance(value, float)
                     else f"variable {name} equal {value}")
    return "\n".join(lines) + "\n"
