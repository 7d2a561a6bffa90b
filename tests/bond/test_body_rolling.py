"""EDEM rolling friction between multisphere bodies (the driver's ``ricecal_body_rolling``).

Two rigid dumbbells (two spheres of radius r = 1 m each, density 1000) touch end to end on
the x axis, pressed together by a force F and spinning about x, the contact normal; without
sliding friction the only torque is the rolling one. EDEM's model gives each body
dw/dt = -mu_r F R / I, with R the distance from the contact point to the body's centre of
mass (2 r minus half the overlap: the lever of the body, not of its sphere) and
I = 2 (2/5) m r^2. Those come from the applied force (the normal force balances it), the
geometry and the textbook inertia: none from the driver's code. LIGGGHTS' own models brake
the relative spin instead, so they leave two bodies spinning together untouched.

A couple C about z on a body at rest, above the resistance mu_r F_n R, turns it at
(C - mu_r F_n R) / I_z: once the body slips the resistance is that constant torque.
"""

from __future__ import annotations

import math
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from ricecal.bond import run_deck

pytestmark = pytest.mark.liggghts

DECKS = Path(__file__).parent / "decks"
R_SPHERE, RHO = 1.0, 1000.0
F = 2600.0  # N: about 1 cm of overlap at E = 5e6 Pa
E_STAR = 5e6 / (2 * (1 - 0.3**2))
MASS = RHO * 4 / 3 * math.pi * R_SPHERE**3  # of one sphere
INERTIA = 2 * 0.4 * MASS * R_SPHERE**2  # about x
INERTIA_Z = 2 * (0.4 + 1.0) * MASS * R_SPHERE**2  # about z through the contact of its spheres
# overlap at which the Hertz force balances F: the bodies start there and stay near it
OVERLAP = (3 * F / (4 * E_STAR * math.sqrt(R_SPHERE / 2))) ** (2 / 3)
X_B = 4 * R_SPHERE - OVERLAP  # B's centre of mass


def _run(tmp_path: Path, name: str, *, w0a: float, w0b: float, steps: int,
         mu_r: float | None = 0.01, rr_liggghts: float = 0.0, w0ay: float = 0.0,
         couple: float = 0.0, extra: dict | None = None) -> np.ndarray:
    """Run the two-dumbbell deck; rows of (t, wA, wA', wB, x of A's right sphere, x of B's
    left sphere, wA_y, wA_z) every 200 steps of 5e-4 s."""
    folder = tmp_path / name
    folder.mkdir()
    for f in ("edem_rolling.in", "dumbbell.txt"):
        shutil.copy(DECKS / f, folder / f)
    variables: dict = {"w0a": w0a, "w0ay": w0ay, "w0b": w0b, "F": F, "couple": couple,
                       "xb_lo": X_B - 3e-4, "xb_hi": X_B + 3e-4, "rr_liggghts": rr_liggghts,
                       "steps": steps, "dt": 5e-4, "every": 200}
    if mu_r is not None:
        variables |= {"ricecal_body_rolling": mu_r, "ricecal_body_rolling_estar": E_STAR}
    variables |= extra or {}
    # LIGGGHTS 3.8 insert/pack writes to the screen: -screen none would crash it
    run_deck(folder / "edem_rolling.in", folder, variables=variables,
             extra=["-screen", "screen.txt"], timeout=120)
    return np.loadtxt(folder / "spins.txt", comments="#", ndmin=2)


def _lever(rows: np.ndarray) -> float:
    """Contact point to a body's centre: 2 r minus half the measured overlap."""
    overlap = 2 * R_SPHERE - float(np.mean(rows[:, 5] - rows[:, 4]))
    return 2 * R_SPHERE - overlap / 2


def _slope(rows: np.ndarray, column: int, t_max: float) -> float:
    keep = rows[:, 0] <= t_max
    return float(np.polyfit(rows[keep, 0], rows[keep, column], 1)[0])


def test_each_body_is_braked_against_its_own_spin(tmp_path):
    """Two bodies spinning together (no relative spin) both decelerate at mu_r F R / I."""
    rows = _run(tmp_path, "co", w0a=0.05, w0b=0.05, steps=5000)
    expected = 0.01 * F * _lever(rows) / INERTIA  # 0.0155 rad/s^2: stops at 3.2 s
    assert abs(OVERLAP - (2 * R_SPHERE - np.mean(rows[:, 5] - rows[:, 4]))) < 0.02 * OVERLAP
    for column in (1, 3):  # A and B
        slope = _slope(rows, column, t_max=2.0)
        assert abs(-slope - expected) < 0.005 * expected, (column, slope, expected)
    # the torque is along the spin: no spin about the other axes builds up to speak of
    assert np.max(np.abs(rows[:, 6:8])) < 0.01 * 0.05


def test_liggghts_rolling_leaves_co_rotating_bodies_spinning(tmp_path):
    """LIGGGHTS' epsd2 at the same coefficient acts on the relative spin: zero here."""
    rows = _run(tmp_path, "epsd2", w0a=0.05, w0b=0.05, steps=5000, mu_r=None,
                rr_liggghts=0.01)
    edem = 0.01 * F * _lever(rows) / INERTIA
    for column in (1, 3):
        assert abs(_slope(rows, column, t_max=2.0)) < 0.01 * edem


def test_a_body_at_rest_gets_no_torque_and_a_spin_stops_without_reversing(tmp_path):
    """B does not spin: EDEM gives it no torque (its spin has no direction) while A brakes
    to rest at the EDEM rate and stays there (the cap keeps the torque from reversing it)."""
    rows = _run(tmp_path, "one", w0a=0.05, w0b=0.0, steps=10000)  # 5 s; A stops at 3.2 s
    expected = 0.01 * F * _lever(rows) / INERTIA
    assert abs(-_slope(rows, 1, t_max=2.0) - expected) < 0.005 * expected
    assert np.max(np.abs(rows[:, 3])) < 1e-9
    stopped = rows[rows[:, 0] > 0.05 / expected + 0.2]
    assert len(stopped) > 5
    assert np.max(np.abs(stopped[:, 1])) < 1e-4 * 0.05
    assert rows[:, 1].min() > -1e-4 * 0.05


def test_a_mostly_transverse_spin_stops_without_its_long_axis_part_growing(tmp_path):
    """A spins mostly about y (moment 3.5x its long-axis moment) with a small part about x.
    The torque along -w^ brakes both parts; capped per principal axis, no part grows:
    |w_x| never exceeds its start, and |w| falls steadily to rest."""
    w_x, w_y = 1e-4, 1e-3  # slow: A turns by 1e-4 rad before it stops, the contact holds
    rows = _run(tmp_path, "tilted", w0a=w_x, w0ay=w_y, w0b=0.0, steps=1200,
                extra={"every": 20})
    assert rows[0, 6] == pytest.approx(w_y, rel=0.05)
    assert np.max(np.abs(rows[:, 1])) <= w_x * (1 + 1e-9)
    spin = np.hypot(rows[:, 1], np.hypot(rows[:, 6], rows[:, 7]))
    braking = spin > 0.01 * w_y
    assert braking[:5].all() and not braking[-5:].any()
    assert np.all(np.diff(spin[braking]) < 0)  # the stop takes about 0.23 s
    # at rest A only creeps under the small torque of its tilted contact, which the capped
    # torque can resist only down to a spin of about that torque x dt / I_min (~1e-7 rad/s)
    assert spin[~braking][2:].max() < 1e-4 * w_y


def test_a_couple_above_the_rolling_resistance_turns_the_body_at_the_excess(tmp_path):
    """A couple of twice the resistance turns A at (C - mu_r F_n R) / I_z. Measured against
    the same couple without EDEM rolling, which turns A at C / I_z (the textbook moment,
    within 2 %: the template's Monte Carlo principal axes tilt the dumbbell by ~1e-4 rad off
    the line of the pressing force, a stray torque of ~0.3 N m that both runs carry), with
    F_n the Hertz force of each printed overlap: the bodies start up to 0.3 mm off the
    balance of F, and their contact oscillates with a 0.65 s period."""
    def rows_for(name: str, mu_r: float | None) -> np.ndarray:
        return _run(tmp_path, name, w0a=0.0, w0b=0.0, steps=200, mu_r=mu_r, couple=104.0,
                    extra={"every": 10})

    free, rows = rows_for("free", None), rows_for("slip", 0.01)
    assert _slope(free, 7, t_max=0.1) == pytest.approx(104.0 / INERTIA_Z, rel=0.02)
    overlap = 2 * R_SPHERE - (rows[:, 5] - rows[:, 4])
    hertz = 4 / 3 * E_STAR * np.sqrt(R_SPHERE / 2 * overlap) * overlap
    limit = 0.01 * hertz * (2 * R_SPHERE - overlap / 2)
    assert limit.min() > 0.45 * 104.0 and limit.max() < 0.55 * 104.0  # slipping throughout
    braked = INERTIA_Z * ((free[-1, 7] - free[0, 7]) - (rows[-1, 7] - rows[0, 7]))
    impulse = float(np.sum(0.5 * (limit[1:] + limit[:-1]) * np.diff(rows[:, 0])))
    assert braked == pytest.approx(impulse, rel=0.003)


@pytest.mark.parametrize(("variables", "message"), [
    ({"ricecal_body_rolling": "abc", "ricecal_body_rolling_estar": E_STAR},
     "variable ricecal_body_rolling: not a positive number: 'abc'"),
    ({"ricecal_body_rolling": 0.01}, "variable ricecal_body_rolling_estar: not defined"),
    ({"ricecal_body_rolling": 0.01, "ricecal_body_rolling_estar": -1.0},
     "variable ricecal_body_rolling_estar: not a positive number: '-1.0'"),
    ({"ricecal_body_rolling": 0.01, "ricecal_body_rolling_estar": E_STAR,
      "ricecal_body_rolling_cap": 2.0}, "variable ricecal_body_rolling_cap: above 1"),
])
def test_bad_rolling_variables_end_the_run_with_one_line(tmp_path, driver, variables, message):
    for f in ("edem_rolling.in", "dumbbell.txt"):
        shutil.copy(DECKS / f, tmp_path / f)
    cmd = [str(driver), "-in", "edem_rolling.in", "-log", "log.liggghts", "-echo", "none",
           "-screen", "screen.txt"]
    base = {"w0a": 0.05, "w0ay": 0.0, "w0b": 0.0, "F": F, "couple": 0.0, "xb_lo": X_B - 3e-4,
            "xb_hi": X_B + 3e-4, "rr_liggghts": 0.0, "steps": 10, "dt": 5e-4, "every": 5}
    for name, value in (base | variables).items():
        cmd += ["-var", name, str(value)]
    proc = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2
    assert proc.stderr.strip() == message
