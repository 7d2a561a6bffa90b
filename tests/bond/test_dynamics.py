"""Bonded motion against closed-form answers: rigid rotation, free oscillation, cantilever."""

from __future__ import annotations

import math

import numpy as np
import pytest
from bondkit import Sphere

from ricecal.bond import BondType

pytestmark = pytest.mark.liggghts

R = 1e-3
D = 2 * R
SN, ST = 1e10, 5e9
A = math.pi * R**2
J = math.pi * R**4 / 2
I_B = J / 2


@pytest.mark.parametrize(("axis", "expected_dir"), [("0 0 1", (1, 0, 0)), ("1 0 0", (0, 0, -1))])
def test_rigid_rotation_carries_stored_shear_force(bonded_run, axis, expected_dir):
    """Shear the bond, then rotate the pair rigidly by 90 degrees with fix move.

    A rigid motion must not change any bond force or moment; the stored shear force
    (initially along -y on atom 2) must turn with the pair onto R(90 deg) (-y).
    """
    spheres = [Sphere((0, 0, 0), D, integrate=False), Sphere((D, 0, 0), D, integrate=False)]
    push = 500
    extra = "\n".join([
        "group two id 2",
        "fix push two move linear 0 0.01 0",
        f"run {push}",
        "unfix push",
        f"fix spin all move rotate 0 0 0 {axis} 0.004",  # quarter turn in 1000 steps
        "run 1000",
    ])
    res = bonded_run(spheres, BondType(Sn=SN, St=ST, lambda_=1.0), 0, every=100, extra=extra)
    ft0 = ST * A * 0.01 * push * 1e-6
    state = res.state_frame().set_index("step")
    bond = res.forces_frame().iloc[0]
    ft = np.array([bond.ftx, bond.fty, bond.ftz])
    assert np.linalg.norm(ft - ft0 * np.array(expected_dir)) < 0.01 * ft0
    assert abs(np.linalg.norm(ft) - ft0) < 1e-3 * ft0
    assert abs(bond.fn - state.loc[push, "fn_sum"]) < 1e-3 * ft0
    assert abs(bond.mn) + math.hypot(bond.mtx, bond.mty, bond.mtz) < 1e-6 * ft0 * R
    e_push, e_end = state.loc[push, "energy"], state.loc[1500, "energy"]
    assert abs(e_end - e_push) < 1e-3 * e_push


def test_rigid_rotation_from_rest_gives_no_bond_force(bonded_run):
    """A bonded pair turned rigidly about an off-centre axis keeps a zero bond force."""
    spheres = [Sphere((0, 0, 0), D, integrate=False), Sphere((D, 0, 0), D, integrate=False)]
    extra = "fix spin all move rotate -0.003 0.001 0 0.3 0.4 0.866 0.004"
    res = bonded_run(spheres, BondType(Sn=SN, St=ST, lambda_=1.0), 2000, every=100, extra=extra)
    bond = res.forces_frame().iloc[0]
    # had the contact velocity omitted omega x r, the shear force would be ~St*A*(arc length)
    scale = ST * A * (2 * math.pi / 0.004) * 0.003 * 2000 * 1e-6
    forces = abs(bond.fn) + math.hypot(bond.ftx, bond.fty, bond.ftz)
    moments = abs(bond.mn) + math.hypot(bond.mtx, bond.mty, bond.mtz)
    assert forces < 1e-9 * scale and moments < 1e-9 * scale * R


def test_undamped_axial_oscillation_period_and_energy(bonded_run):
    """Free pair: period 2 pi sqrt(mu / (Sn A)); kinetic + bond energy is conserved."""
    rho, v0, dt = 1000.0, 0.01, 2e-7
    gap = 0.1 * D
    spheres = [Sphere((0, 0, 0), D, rho=rho, v=(-v0, 0, 0)),
               Sphere((D + gap, 0, 0), D, rho=rho, v=(v0, 0, 0))]
    m = rho * 4 / 3 * math.pi * R**3
    period = 2 * math.pi * math.sqrt((m / 2) / (SN * A))
    steps = int(round(10 * period / dt))
    extra = "compute ke all ke\nfix keout all ave/time 1 1 1 c_ke file ke.txt"
    res = bonded_run(spheres, BondType(Sn=SN, St=ST, lambda_=1.0), steps, dt=dt, extra=extra)
    state = res.state_frame()
    t, fn = state.time.to_numpy(), state.fn_sum.to_numpy()
    k = np.nonzero(np.sign(fn[1:]) != np.sign(fn[:-1]))[0]
    k = k[fn[k] != 0]
    crossings = t[k] - fn[k] * (t[k + 1] - t[k]) / (fn[k + 1] - fn[k])
    measured = 2 * np.mean(np.diff(crossings))
    assert len(crossings) >= 18
    assert abs(measured - period) / period < 0.01
    ke = np.loadtxt(res.folder / "ke.txt", comments="#")
    ke_by_step = dict(zip(ke[:, 0].astype(int), ke[:, 1], strict=True))
    total = np.array([ke_by_step[s] + e for s, e in zip(state.step, state.energy, strict=True)
                      if s in ke_by_step])
    e0 = 0.5 * 2 * m * v0**2
    assert abs(total[0] - e0) / e0 < 0.01
    assert np.max(np.abs(total - e0)) / e0 < 0.01
    assert state.energy.max() > 0.9 * e0  # energy really moves into the bond


def test_bond_damping_gives_the_damping_ratio(bonded_run):
    """damp = zeta: the axial spring force decays by exp(-2 pi zeta / sqrt(1 - zeta^2))
    per period (dashpot 2 zeta sqrt(mu Sn A) on the normal relative velocity)."""
    rho, v0, dt, zeta = 1000.0, 0.01, 2e-7, 0.05
    spheres = [Sphere((0, 0, 0), D, rho=rho, v=(-v0, 0, 0)),
               Sphere((1.1 * D, 0, 0), D, rho=rho, v=(v0, 0, 0))]
    m = rho * 4 / 3 * math.pi * R**3
    period = 2 * math.pi * math.sqrt((m / 2) / (SN * A))
    steps = int(round(6 * period / dt))
    res = bonded_run(spheres, BondType(Sn=SN, St=ST, lambda_=1.0, damp=zeta), steps, dt=dt)
    fn = res.state_frame().fn_sum.to_numpy()
    peaks = [k for k in range(1, len(fn) - 1) if fn[k] > fn[k - 1] and fn[k] >= fn[k + 1]
             and fn[k] > 0]
    ratios = fn[peaks[1:]] / fn[peaks[:-1]]
    expected = math.exp(-2 * math.pi * zeta / math.sqrt(1 - zeta**2))
    assert len(ratios) >= 4
    assert np.all(np.abs(ratios - expected) < 0.01 * expected)


def test_clamped_chain_cantilever_tip_deflection(bonded_run):
    """N bonds, first sphere clamped, transverse tip load P, damped to rest.

    Rigid spheres joined by the bond springs: each bond carries shear P and moment
    P a_k (a_k = lever from bond k to the tip), so the tip deflects
    delta = P (N / (St A) + sum a_k^2 / (Sn I)).
    """
    n_bonds, spacing, load = 5, 1.01 * D, 1e-4
    spheres = [Sphere((0, 0, 0), D, integrate=False)]
    spheres += [Sphere((k * spacing, 0, 0), D, rho=1000.0) for k in range(1, n_bonds + 1)]
    tip = n_bonds + 1
    extra = "\n".join([
        f"group tip id {tip}",
        f"fix load tip addforce 0 {load!r} 0",
        "fix calm moving viscous 0.002",
        f"variable ty equal y[{tip}]",
        f"variable tvy equal vy[{tip}]",
        "fix out all print 1000 \"${ty} ${tvy}\" file tip.txt screen no",
    ])
    bond = BondType(Sn=SN, St=ST, lambda_=1.0, damp=0.5)
    res = bonded_run(spheres, bond, 40000, pairs=[(k, k + 1) for k in range(1, tip)],
                     extra=extra, every=1000)
    levers = [(n_bonds - k + 0.5) * spacing for k in range(1, n_bonds + 1)]
    expected = load * (n_bonds / (ST * A) + sum(a * a for a in levers) / (SN * I_B))
    tip_out = np.loadtxt(res.folder / "tip.txt", comments="#")
    assert abs(tip_out[-1, 1]) * 1e-3 < 0.01 * expected  # at rest: moves < 1 % of delta per ms
    assert abs(tip_out[-1, 0] - expected) / expected < 0.01
    assert abs(tip_out[-2, 0] - tip_out[-1, 0]) < 1e-3 * expected  # converged
