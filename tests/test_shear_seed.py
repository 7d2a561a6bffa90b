"""Bonded seed and shear-test inputs (no engine): bond layout, radius rule, files, time step."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from ricecal.bond.files import BondType
from ricecal.errors import RicecalError
from ricecal.physical.shear import PARAMETERS, ShearTest, plan, rayleigh_time
from ricecal.render import render_deck
from ricecal.seed import STATES
from ricecal.seed.bonded import (
    BOND_RADIUS_FACTOR,
    build_bonded_seed,
    effective_bond_radius,
    joint_sideways,
    write_atom_data,
    write_seed_bonds,
)

BUD_R, BUMP_R, GAP = 0.35e-3, 0.30e-3, 0.05e-3  # SeedDimensions defaults


def _chain_pairs(n: int, spacing: float, reach: float) -> int:
    """Pairs of a straight chain of n equal spheres closer than ``reach`` (centre distance)."""
    return sum(n - k for k in range(1, n) if k * spacing <= reach + 1e-12)


@pytest.mark.parametrize(("state", "n_bud"), [("bud1", 2), ("bud2", 4), ("bud3", 6)])
def test_bud_chain_bonds_follow_the_contact_radius_rule(state: str, n_bud: int) -> None:
    """Bud spheres span gap+r .. L-r past the tip; pairs bond within 1.3 (r1 + r2)."""
    bonded = build_bonded_seed(state)
    length = STATES[state]
    spacing = (length - GAP - 2 * BUD_R) / (n_bud - 1)
    expected_internal = _chain_pairs(n_bud, spacing, 1.3 * 2 * BUD_R)
    assert len(bonded.bud_ids) == n_bud
    assert bonded.n_joint == 1  # only the first bud sphere is near the matrix tip sphere
    assert bonded.n_internal == expected_internal
    assert {"bud1": 1, "bud2": 5, "bud3": 9}[state] == expected_internal


def test_broken_breast_has_one_bond_across_the_gap() -> None:
    bonded = build_bonded_seed("broken_breast")
    assert (bonded.n_joint, bonded.n_internal) == (1, 0)
    assert bonded.surface_gap()[0] == pytest.approx(GAP, rel=1e-9)
    assert bonded.seed.radii[bonded.pairs[0, 1]] == pytest.approx(BUMP_R)


@pytest.mark.parametrize("state", ["bud1", "bud2", "bud3"])
def test_bud_length_from_the_sphere_surfaces(state: str) -> None:
    s = build_bonded_seed(state).seed
    tip = max(c[0] + r for c, r, b in zip(s.centers, s.radii, s.is_bud, strict=True) if not b)
    far = max(c[0] + r for c, r, b in zip(s.centers, s.radii, s.is_bud, strict=True) if b)
    assert far - tip == pytest.approx(STATES[state], rel=1e-9)


def test_joint_bond_touches_the_matrix_tip_sphere_only() -> None:
    for state in STATES:
        bonded = build_bonded_seed(state)
        s = bonded.seed
        matrix = [int(k) for pair in bonded.pairs[bonded.joint] for k in pair if not s.is_bud[k]]
        tip = int(np.argmax(np.where(s.is_bud, -np.inf, s.centers[:, 0] + s.radii)))
        assert matrix == [tip]
        assert not np.any(s.is_bud[bonded.pairs].sum(axis=1) == 0)  # no matrix-matrix bonds


def test_bond_radius_is_capped_at_twice_the_smaller_radius() -> None:
    assert BOND_RADIUS_FACTOR == 2.0
    # paper: 0.5 mm lies in [1.2, 2.0] x the smaller sphere radius for bud and bump
    for r in (BUD_R, BUMP_R):
        assert 1.2 * r <= 0.5e-3 <= 2.0 * r
    assert build_bonded_seed("bud2").bond_radius == pytest.approx(0.5e-3)
    assert build_bonded_seed("bud2", bond_radius=1.0e-3).bond_radius == pytest.approx(0.7e-3)
    assert build_bonded_seed("broken_breast", bond_radius=1.0e-3).bond_radius[0] == \
        pytest.approx(0.6e-3)
    rb = effective_bond_radius(0.5e-3, np.array([1e-3, 0.2e-3]), np.array([0.35e-3, 1e-3]))
    assert rb == pytest.approx([0.5e-3, 0.4e-3])
    with pytest.raises(RicecalError, match="bond_radius"):
        effective_bond_radius(0.0, np.array([1e-3]), np.array([1e-3]))


def test_sideways_turn_keeps_distances_and_puts_the_bump_at_plus_y() -> None:
    bonded = build_bonded_seed("broken_breast")
    turned = joint_sideways(bonded)
    c0, c1 = bonded.seed.centers, turned.seed.centers
    d0 = np.linalg.norm(c0[:, None] - c0[None], axis=2)
    d1 = np.linalg.norm(c1[:, None] - c1[None], axis=2)
    assert np.allclose(d0, d1, atol=1e-15)
    bump = c1[bonded.seed.is_bud][0]
    assert bump[2] == pytest.approx(0.0, abs=1e-15)
    assert bump[1] == pytest.approx(math.hypot(c0[-1, 1], c0[-1, 2]))
    straight = build_bonded_seed("bud1")
    assert joint_sideways(straight) is straight


def test_atom_data_and_bond_file_round_trip(tmp_path: Path) -> None:
    bonded = build_bonded_seed("bud2")
    data = write_atom_data(bonded, tmp_path / "seed.data", 1060.0, (-1, 1, -1, 1, -1, 1))
    lines = data.read_text().splitlines()
    atoms = [ln.split() for ln in lines[lines.index("Atoms") + 2:]]
    assert len(atoms) == bonded.seed.n_spheres == 11
    types = [int(a[1]) for a in atoms]
    assert types == [1] * 7 + [2] * 4
    diam = np.array([float(a[2]) for a in atoms])
    assert diam == pytest.approx(2 * bonded.seed.radii)
    assert {float(a[3]) for a in atoms} == {1060.0}
    joint = BondType(1e8, 9e7, 2e5, 3e5, radius=5e-4, damp=0.1)
    inner = BondType(1e8, 9e7, 2e6, 3e6, radius=5e-4, damp=0.1)
    text = write_seed_bonds(bonded, tmp_path / "bonds.txt", joint, inner).read_text()
    type_lines = [ln.split() for ln in text.splitlines() if ln.startswith("type")]
    assert [t[1] for t in type_lines] == ["1", "2"]
    assert type_lines[0][type_lines[0].index("sigma_c") + 1] == "200000.0"
    assert type_lines[1][type_lines[1].index("sigma_c") + 1] == "2000000.0"
    bonds = [tuple(map(int, ln.split())) for ln in text.splitlines() if ln[:1].isdigit()]
    assert bonds[0] == (7, 8, 1)  # matrix tip sphere (id 7) - first bud sphere (id 8)
    assert all(t == 2 for _, _, t in bonds[1:]) and len(bonds) == 6


def test_table6_ranges_are_inside_the_declared_parameters() -> None:
    table6 = {"sn": (0.30e8, 1.90e8), "st": (0.37e8, 1.77e8), "sigma_c": (0.05e6, 2.05e6),
              "tau_c": (0.05e6, 2.05e6)}
    for name, (low, high) in table6.items():
        p = PARAMETERS[name]
        assert p.low <= low and high <= p.high
    assert PARAMETERS["state"].choices == tuple(STATES)
    table2 = {"tool_density": 7850.0, "tool_poisson": 0.3, "tool_shear_modulus": 7.9e9,
              "e_tool_seed": 0.42, "mu_tool_seed": 0.52, "rr_tool_seed": 0.01}
    assert {k: PARAMETERS[k].default for k in table2} == table2


def test_time_step_respects_rayleigh_and_bond_limits() -> None:
    # Rayleigh time of the 0.35 mm bud sphere: pi R sqrt(rho/G) / (0.1631 nu + 0.8766)
    t_r = math.pi * 0.35e-3 * math.sqrt(1060 / 1.08e8) / (0.1631 * 0.25 + 0.8766)
    assert rayleigh_time(0.35e-3, 1060, 1.08e8, 0.25) == pytest.approx(t_r, rel=1e-12)
    soft = plan({"state": "bud2"})
    assert soft.dt == pytest.approx(0.2 * t_r, rel=1e-9)  # soft bonds: Rayleigh governs
    stiff = plan({"state": "bud2", "sn": 1e10, "st": 1e10})
    # shear spring of the clamped joint sphere alone: sqrt(St A / m)
    m = 1060 * 4 / 3 * math.pi * 0.35e-3**3
    omega_shear = math.sqrt(1e10 * math.pi * 0.5e-3**2 / m)
    assert stiff.bond_omega >= omega_shear
    assert stiff.dt <= 0.1 / omega_shear and stiff.dt < soft.dt


def test_prepare_and_render_write_a_complete_run_folder(tmp_path: Path) -> None:
    test = ShearTest()
    values = {k: p.default for k, p in PARAMETERS.items()} | {"state": "bud3"}
    deck = render_deck(test.template, values, PARAMETERS)
    assert "fix blade all mesh/surface/stress file blade.stl type 3 stress on" in deck
    assert "move/mesh mesh blade linear 0.0 0.0 -0.01" in deck
    test.prepare(values, tmp_path)
    for name in ("seed.data", "bonds.txt", "blade.stl", "cylinder.stl", "setup.in",
                 "shear_plan.json"):
        assert (tmp_path / name).is_file(), name
    setup = (tmp_path / "setup.in").read_text()
    assert "variable E_tool equal 20540000000" in setup  # 2 G (1 + nu) = 2 * 7.9e9 * 1.3
    with pytest.raises(RicecalError, match="state"):
        render_deck(test.template, values | {"state": "bud4"}, PARAMETERS)
    with pytest.raises(RicecalError, match="blade_speed"):
        render_deck(test.template, values | {"blade_speed": 5.0}, PARAMETERS)


def test_blade_sits_past_the_tip_and_jitters_only_with_a_seed() -> None:
    tip = build_bonded_seed("bud2").tip_x
    nominal = plan({"state": "bud2"})
    assert nominal.blade_x == pytest.approx(tip + 0.02e-3 + 0.15e-3, rel=1e-12)
    # first touch: blade corner at tip + 0.32 mm over the bud sphere centred at tip + 0.40 mm
    assert nominal.blade_z0 == pytest.approx(math.sqrt(BUD_R**2 - 0.08e-3**2) + 2e-6, rel=1e-9)
    shifted = [plan({"state": "bud2", "random_seed": s}).blade_x for s in (10007, 10009, 10037)]
    assert all(abs(x - nominal.blade_x) <= 0.02e-3 for x in shifted)
    assert len(set(shifted)) == 3
    assert plan({"state": "bud2", "random_seed": 10007}).blade_x == shifted[0]
    assert plan({"state": "bud2", "random_seed": 10007, "blade_jitter": 0.0}).blade_x == \
        nominal.blade_x


def test_responses_of_an_unfinished_run_name_the_missing_file(tmp_path: Path) -> None:
    test = ShearTest()
    values = {k: p.default for k, p in PARAMETERS.items()}
    with pytest.raises(RicecalError, match="shear_plan.json"):
        test.responses(tmp_path)
    test.prepare(values, tmp_path)
    with pytest.raises(RicecalError, match="blade_force.txt"):
        test.responses(tmp_path)


def test_rate_dependent_bonds_reach_the_bond_file_only_when_asked(tmp_path: Path) -> None:
    test = ShearTest()
    values = {k: p.default for k, p in PARAMETERS.items()} | {"state": "bud2"}
    test.prepare(values, tmp_path / "plain")
    plain = [ln for ln in (tmp_path / "plain" / "bonds.txt").read_text().splitlines()
             if ln.startswith("type")]
    assert len(plain) == 2 and not any("rate_" in ln for ln in plain)
    test.prepare(values | {"bond_rate_exponent": 0.2, "bond_rate_reference": 50.0},
                 tmp_path / "rated")
    rated = [ln.split() for ln in (tmp_path / "rated" / "bonds.txt").read_text().splitlines()
             if ln.startswith("type")]
    for words, before in zip(rated, plain, strict=True):
        assert words[:-4] == before.split()  # the same bond, with the two keys appended
        assert words[-4:] == ["rate_exponent", "0.2", "rate_reference", "50.0"]
    with pytest.raises(RicecalError, match="bond_rate_exponent"):
        render_deck(test.template, values | {"bond_rate_exponent": 2.0}, PARAMETERS)
