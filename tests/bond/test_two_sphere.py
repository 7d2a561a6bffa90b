"""Two bonded spheres moved at prescribed rates against closed-form bond answers.

The spheres are made extremely heavy, so the bond does not change their prescribed
translation and spin: after time t the bond must hold exactly the analytic elastic
response of a parallel bond (Potyondy & Cundall 2004) with A = pi R^2, J = pi R^4 / 2,
I = J / 2, and break at the analytic step.
"""

from __future__ import annotations

import math

import pytest
from bondkit import Sphere, sphere_deck

from ricecal.bond import BondType, read_bond_forces, run_deck, write_bond_file

pytestmark = pytest.mark.liggghts

R = 1e-3  # sphere and bond radius (lambda = 1)
D = 2 * R
SN, ST = 1e10, 5e9
A = math.pi * R**2
J = math.pi * R**4 / 2
I_B = J / 2
DT = 1e-6
V = 0.01  # m/s
W = 1.0  # rad/s


def rel(a: float, b: float) -> float:
    return abs(a - b) / abs(b)


def pair(v2=(0.0, 0.0, 0.0), w1=(0.0, 0.0, 0.0), w2=(0.0, 0.0, 0.0)) -> list[Sphere]:
    return [Sphere((0.0, 0.0, 0.0), D, w=w1), Sphere((D, 0.0, 0.0), D, v=v2, w=w2)]


def unbreakable() -> BondType:
    return BondType(Sn=SN, St=ST, lambda_=1.0)


def test_tension_stiffness_is_sn_times_area(bonded_run):
    steps = 1000
    res = bonded_run(pair(v2=(V, 0, 0)), unbreakable(), steps)
    bond = res.forces_frame().iloc[0]
    expected = -SN * A * V * steps * DT  # negative = tension
    assert rel(bond.fn, expected) < 1e-3
    assert math.hypot(bond.ftx, bond.fty, bond.ftz) < 1e-6 * abs(expected)
    assert rel(bond.sigma, -expected / A) < 1e-3
    assert len(res.breaks_frame()) == 0


def test_tension_breaks_at_sigma_c_times_area(bonded_run):
    sigma_c = 5.0537e4
    res = bonded_run(pair(v2=(V, 0, 0)), BondType(Sn=SN, St=ST, sigma_c=sigma_c, lambda_=1.0),
                     800)
    breaks = res.breaks_frame()
    assert len(breaks) == 1
    event = breaks.iloc[0]
    assert event["mode"] == "tension"
    assert (event.id1, event.id2) == (1, 2)
    assert event.step == math.ceil(sigma_c / (SN * V * DT))
    assert sigma_c <= event.sigma < sigma_c * 1.01
    state = res.state_frame().set_index("step")
    last_force = -state.loc[event.step - 1, "fn_sum"]  # tension just before the break
    assert rel(last_force, sigma_c * A) < 0.01
    assert state.loc[event.step, "nbonds"] == 0 and state.loc[event.step, "nbroken"] == 1


def test_compression_never_breaks_in_normal_mode(bonded_run):
    sigma_c = 5.0e4  # compression reaches 4x this stress
    steps = 2000
    res = bonded_run(pair(v2=(-V, 0, 0)), BondType(Sn=SN, St=ST, sigma_c=sigma_c, lambda_=1.0),
                     steps, every=100)
    assert len(res.breaks_frame()) == 0
    bond = res.forces_frame().iloc[0]
    assert bond.active == 1
    assert rel(bond.fn, SN * A * V * steps * DT) < 1e-3  # positive = compression
    assert bond.sigma < 0


def test_shear_stiffness_is_st_times_area(bonded_run):
    steps = 1000
    res = bonded_run(pair(v2=(0, V, 0)), unbreakable(), steps)
    bond = res.forces_frame().iloc[0]
    expected = ST * A * V * steps * DT
    assert rel(-bond.fty, expected) < 0.01  # opposes the motion of atom 2
    assert rel(math.hypot(bond.ftx, bond.fty, bond.ftz), expected) < 1e-3
    assert abs(bond.fn) < 0.01 * expected


def test_shear_breaks_at_tau_c_times_area(bonded_run):
    tau_c = 2.5268e4
    res = bonded_run(pair(v2=(0, V, 0)), BondType(Sn=SN, St=ST, tau_c=tau_c, lambda_=1.0), 800)
    event = res.breaks_frame().iloc[0]
    assert event["mode"] == "shear"
    assert event.step == math.ceil(tau_c / (ST * V * DT))
    state = res.state_frame().set_index("step")
    assert rel(state.loc[event.step - 1, "ft_sum"], tau_c * A) < 0.01


def test_twist_moment_and_breaking_moment(bonded_run):
    steps = 1000
    spin = dict(w1=(-W, 0, 0), w2=(W, 0, 0))  # relative twist rate 2W about the bond axis
    res = bonded_run(pair(**spin), unbreakable(), steps, name="elastic")
    bond = res.forces_frame().iloc[0]
    theta = 2 * W * steps * DT
    assert rel(bond.mn, -ST * J * theta) < 1e-3
    assert abs(bond.fn) + math.hypot(bond.ftx, bond.fty, bond.ftz) < 1e-9
    tau_c = 5.0537e3
    res = bonded_run(pair(**spin), BondType(Sn=SN, St=ST, tau_c=tau_c, lambda_=1.0), 800,
                     name="break")
    event = res.breaks_frame().iloc[0]
    assert event["mode"] == "shear"
    assert event.step == math.ceil(tau_c / (ST * R * 2 * W * DT))
    state = res.state_frame().set_index("step")
    assert rel(-state.loc[event.step - 1, "mn_sum"], tau_c * J / R) < 0.01


def test_bending_moment_and_breaking_moment(bonded_run):
    steps = 1000
    spin = dict(w1=(0, 0, -W), w2=(0, 0, W))  # opposite spins: pure bending, no shear
    res = bonded_run(pair(**spin), unbreakable(), steps, name="elastic")
    bond = res.forces_frame().iloc[0]
    theta = 2 * W * steps * DT
    assert rel(bond.mtz, -SN * I_B * theta) < 1e-3
    assert math.hypot(bond.ftx, bond.fty, bond.ftz) < 1e-6 * SN * I_B * theta / R
    sigma_c = 1.01074e4
    res = bonded_run(pair(**spin), BondType(Sn=SN, St=ST, sigma_c=sigma_c, lambda_=1.0), 800,
                     name="break")
    event = res.breaks_frame().iloc[0]
    assert event["mode"] == "tension"  # bending stress is tensile on one side
    assert event.step == math.ceil(sigma_c / (SN * R * 2 * W * DT))
    state = res.state_frame().set_index("step")
    assert rel(state.loc[event.step - 1, "mt_sum"], sigma_c * I_B / R) < 0.01


def test_bond_radius_and_per_bond_parameters(bonded_run):
    """An explicit radius and inline parameters override lambda and the type table."""
    rb = 0.5e-3
    text = (f"type 1 Sn {SN} St {ST} sigma_c inf tau_c inf lambda 1.0\n"
            f"1 2 Sn {2 * SN} St {ST} sigma_c inf tau_c inf radius {rb}\n")
    steps = 1000
    res = bonded_run(pair(v2=(V, 0, 0)), None, steps, bond_text=text)
    bond = res.forces_frame().iloc[0]
    assert bond.type == 0 and rel(bond.radius, rb) < 1e-9
    assert rel(bond.fn, -2 * SN * math.pi * rb**2 * V * steps * DT) < 1e-3


def test_runs_split_by_include_and_loop_integrate_each_step_once(tmp_path, driver):
    """setup() of every run calls the callback again: it must not add another increment.

    Ten runs of 100 steps made by a loop in an included file equal one run of 1000.
    """
    loop = "\n".join(["variable k loop 10", "label again", "include chunk.in", "next k",
                      "jump SELF again"])
    (tmp_path / "chunk.in").write_text("run 100\n")
    (tmp_path / "deck.in").write_text(sphere_deck(pair(v2=(V, 0, 0)), 0, extra=loop))
    bonds = write_bond_file(tmp_path / "b.txt", {1: unbreakable()}, [(1, 2)])
    run_deck(tmp_path / "deck.in", tmp_path, bonds=bonds, forces=tmp_path / "f.csv",
             extra=["-screen", "none"], timeout=60)
    bond = read_bond_forces(tmp_path / "f.csv").iloc[0]
    assert rel(bond.fn, -SN * A * V * 1000 * DT) < 1e-3


def test_bond_file_named_after_the_first_run_is_read_then(tmp_path, driver):
    """A deck may name its bond file (variable ricecal_bonds) after a run that made its atoms:
    the bonds start at the next run, stress-free at the positions of that moment."""
    later = "run 300\nvariable ricecal_bonds string b.txt"
    (tmp_path / "deck.in").write_text(sphere_deck(pair(v2=(V, 0, 0)), 500, extra=later))
    write_bond_file(tmp_path / "b.txt", {1: unbreakable()}, [(1, 2)])
    run_deck(tmp_path / "deck.in", tmp_path, forces=tmp_path / "f.csv",
             extra=["-screen", "none"], timeout=60)
    bond = read_bond_forces(tmp_path / "f.csv").iloc[0]
    assert rel(bond.fn, -SN * A * V * 500 * DT) < 1e-3  # only the 500 steps after naming it
