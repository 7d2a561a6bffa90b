"""Campaign runner cost: (a) wrapper overhead, (b) parallel speed-up with 2 workers.

(a) a serial campaign of short real LIGGGHTS runs: campaign wall time (in-process, and the whole
    ``ricecal run`` command including Python start-up) over the sum of the engine's wall times.
    Goal: at most 1.05.
(b) 4 runs with 2 workers against the same 4 runs with 1 worker. Goal: at least 1.8.
Run: ``make bench`` (or ``.venv/bin/python benchmarks/bench_runner.py``).
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from ricecal.campaign import execute_table  # noqa: E402
from ricecal.physical import make_test  # noqa: E402
from ricecal.plan import plan_runs  # noqa: E402
from ricecal.spec import load_spec  # noqa: E402

DECKS = ROOT / "tests" / "decks"


def _spec(folder: Path, levels: int, steps: int) -> Path:
    shutil.copy(DECKS / "fall.in.j2", folder / "fall.in.j2")
    text = (DECKS / "fall.yaml").read_text()
    text = text.replace("levels: 2", f"levels: {levels}")
    text = text.replace("n_atoms: {default: 20", "n_atoms: {default: 200")
    text = text.replace("steps: {default: 20000", f"steps: {{default: {steps}")
    path = folder / "bench.yaml"
    path.write_text(text)
    return path


def _campaign(spec_path: Path, out: Path, workers: int) -> tuple[float, float]:
    spec = load_spec(spec_path)
    test = make_test(spec, spec_path.parent)
    start = time.perf_counter()
    result = execute_table(test, plan_runs(spec, test), out, spec.run, workers=workers,
                           progress=False)
    wall = time.perf_counter() - start
    assert result.missing.empty, result.missing
    return wall, result.engine_wall_s


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        spec = _spec(folder, levels=6, steps=30000)
        wall, engine = _campaign(spec, folder / "a", workers=1)
        print(f"(a) serial campaign, 6 runs: wall {wall:.2f} s, engine {engine:.2f} s, "
              f"overhead ratio {wall / engine:.3f} (goal <= 1.05)")
        start = time.perf_counter()
        done = subprocess.run([str(Path(sys.executable).parent / "ricecal"), "run", str(spec),
                               "--out", str(folder / "a_cli"), "--workers", "1",
                               "--no-progress"], capture_output=True, text=True)
        cli_wall = time.perf_counter() - start
        assert done.returncode == 0, done.stderr
        print(f"    same campaign as the 'ricecal run' command: wall {cli_wall:.2f} s, ratio "
              f"{cli_wall / engine:.3f} (includes Python start-up and imports)")
        spec4 = _spec(folder, levels=4, steps=40000)
        one, _ = _campaign(spec4, folder / "b1", workers=1)
        two, _ = _campaign(spec4, folder / "b2", workers=2)
        print(f"(b) 4 runs: 1 worker {one:.2f} s, 2 workers {two:.2f} s, speed-up "
              f"{one / two:.2f} (goal >= 1.8)")


if __name__ == "__main__":
    main()
