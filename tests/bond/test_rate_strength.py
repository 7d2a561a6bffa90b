"""Rate-dependent bond strengths against the closed-form break of a bond loaded at a constant rate.

With ``rate_exponent`` n and ``rate_reference`` r0 (docs/bonds.md) the critical stresses are
multiplied by max(1, rate / r0)^n, rate = (|v| + R_B |w|) / L (relative speed at the contact
point, relative spin, current bond length).  The spheres are so heavy that the bond does not
change their prescribed motion, so the stress after k steps is known exactly and the break
step follows from the first k at which that stress reaches the raised strength, computed
here step by step from the model's equations.
"""

from __future__ import annotations

import math

import pytest
from bondkit import Sphere

from ricecal.bond import BondType
from ricecal.errors import RicecalError

pytestmark = pytest.mark.liggghts

R = 1e-3  # sphere and bond radius (lambda = 1)
D = 2 * R
SN, ST = 1e10, 5e9
DT = 1e-6
SIGMA_C = 5.0537e4  # rate-independent tension break after 506 steps at 0.01 m/s
TAU_C = 2.5268e4
N = 0.3
RATE_REF = 0.5  # 1/s; a pull at 0.01 m/s strains the 2 mm bond at about 5 /s


def pull(v: float) -> list[Sphere]:
    return [Sphere((0.0, 0.0, 0.0), D), Sphere((D, 0.0, 0.0), D, v=(v, 0.0, 0.0))]


def slide(v: float) -> list[Sphere]:
    return [Sphere((0.0, 0.0, 0.0), D), Sphere((D, 0.0, 0.0), D, v=(0.0, v, 0.0))]


def factor(rate: float, n: float = N, ref: float = RATE_REF) -> float:
    return max(1.0, rate / ref) ** n


def tension_break_step(v: float, **kw: float) -> int:
    """First step whose tensile stress Sn v k dt reaches sigma_c times the rate factor."""
    for k in range(1, 100_000):
        length = D + v * k * DT
        if SN * v * k * DT >= SIGMA_C * factor(v / length, **kw):
            return k
    raise AssertionError("no break")


def shear_break_step(v: float) -> int:
    """The same for a sideways slide: stress St v k dt, bond length sqrt(D^2 + (v k dt)^2)."""
    for k in range(1, 100_000):
        length = math.hypot(D, v * k * DT)
        if ST * v * k * DT >= TAU_C * factor(v / length):
            return k
    raise AssertionError("no break")


def rated(**kw: float) -> BondType:
    return BondType(Sn=SN, St=ST, lambda_=1.0, rate_exponent=N, rate_reference=RATE_REF, **kw)


@pytest.mark.parametrize("v", [0.01, 0.04])
def test_tension_strength_grows_as_rate_to_the_n(bonded_run, v):
    res = bonded_run(pull(v), rated(sigma_c=SIGMA_C), 3000)
    event = res.breaks_frame().iloc[0]
    assert event["mode"] == "tension"
    expected = tension_break_step(v)
    assert abs(event.step - expected) <= 1, (event.step, expected)
    # the break stress is sigma_c times (v / (L r0))^n: about 2.0 at 0.01 m/s, 3.0 at 0.04
    length = D + v * event.step * DT
    assert event.strength_factor == pytest.approx(factor(v / length), rel=1e-6)
    assert event.sigma == pytest.approx(SIGMA_C * factor(v / length), rel=0.005)


def test_rate_below_the_reference_leaves_the_strength_unchanged(bonded_run):
    res = bonded_run(pull(0.01), BondType(Sn=SN, St=ST, sigma_c=SIGMA_C, lambda_=1.0,
                                          rate_exponent=N, rate_reference=100.0), 800)
    event = res.breaks_frame().iloc[0]
    assert event.step == math.ceil(SIGMA_C / (SN * 0.01 * DT))  # the rate-independent step
    assert event.strength_factor == 1.0


def test_shear_strength_is_raised_by_the_same_factor(bonded_run):
    v = 0.02
    res = bonded_run(slide(v), rated(tau_c=TAU_C), 3000)
    event = res.breaks_frame().iloc[0]
    assert event["mode"] == "shear"
    assert abs(event.step - shear_break_step(v)) <= 1


def test_spin_counts_with_the_bond_radius(bonded_run):
    """Opposite spins +-W about z: pure bending, the contact point halves move together
    (|v| = 0) and the relative spin is 2 W, so rate = (0 + R 2 W) / (2 R) = W."""
    w = 20.0
    spheres = [Sphere((0.0, 0.0, 0.0), D, w=(0, 0, -w)), Sphere((D, 0.0, 0.0), D, w=(0, 0, w))]
    sigma_c = 1.01074e4
    res = bonded_run(spheres, rated(sigma_c=sigma_c), 3000)
    event = res.breaks_frame().iloc[0]
    assert event["mode"] == "tension"
    # bending stress Sn R theta with theta = 2 W k dt against sigma_c (W / r0)^n
    expected = math.ceil(sigma_c * factor(w) / (SN * R * 2 * w * DT))
    assert abs(event.step - expected) <= 1, (event.step, expected)


def test_bond_type_validates_and_writes_the_rate_keys():
    assert "rate_exponent" not in BondType(Sn=1, St=1).line_params()
    words = rated().line_params().split()
    assert words[words.index("rate_exponent") + 1] == repr(N)
    assert words[words.index("rate_reference") + 1] == repr(RATE_REF)
    with pytest.raises(RicecalError, match="rate_reference"):
        BondType(Sn=1, St=1, rate_exponent=0.2)
    with pytest.raises(RicecalError, match="rate_exponent"):
        BondType(Sn=1, St=1, rate_exponent=-0.2, rate_reference=1.0)
    with pytest.raises(RicecalError, match="rate_reference"):
        BondType(Sn=1, St=1, rate_exponent=0.2, rate_reference=0.0)
