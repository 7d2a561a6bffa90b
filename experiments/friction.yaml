# Seed friction calibrated on the side-wall-collapse stacking test (paper: Tables 1, 3-5).
# Run: make calibrate-friction   (or: ricecal calibrate experiments/friction.yaml [--quick])
name: friction
test: stacking
response: angle_deg
target_key: target_angle_deg
target: 41.41
target_source: "measured: mean of 3 stacking tests (paper)"
output: results/friction
# Model defaults (ricecal/physical/stacking.py; the study in docs/stacking.md): 600 seeds of
# 11 sphere stations, G = 2.16e6 Pa (Table 1 / 50, for a 4.5x longer time step), Table 1
# contact values, baffle lifted at 1 m/s, stop when KE is low and no sphere moves > 1 cm/s.
fixed: {}
quick:          # smoke-test preset: a 2-seed-high bed, its angle means little (docs/stacking.md)
  n_seeds: 150
  seed_spheres: 7
  box_depth_seeds: 2.0   # a randomly rotated seed needs the room (docs/stacking.md round J)
  insertion_rate: 750.0  # at 1500/s the small face skips long seeds (mix off by 0.27)
  min_collapse_time: 0.15
  collapse_max_time: 0.6
  stop_vmax: 0.02        # of the pile; 0.05 (0.1 before the stop watched the pile only) left piles moving
run: {timeout_s: 1800, retries: 1}
# Plackett-Burman screen of the Table 1 contact parameters plus the seed-floor friction and
# the surface moisture of sprouted seeds (SJKR cohesion energy density). Seed-seed static and
# rolling friction span the paper's Table 1 ranges (0.42-0.70, 0.04-0.10); the others span
# plausible values around Table 1. Cohesion: 3e4 J/m^3 pulls two seed spheres together with
# ~20 % of a seed's weight at the bed's typical contact (a water bridge between wet grains
# can hold ~2 weights); docs/stacking.md round J.
screen:
  factors:
    mu_seed_seed: {low: 0.42, high: 0.70}
    rr_seed_seed: {low: 0.04, high: 0.10}
    e_seed_seed: {low: 0.30, high: 0.60}
    mu_seed_wall: {low: 0.20, high: 0.50}
    rr_seed_wall: {low: 0.05, high: 0.22}
    e_seed_wall: {low: 0.30, high: 0.70}
    mu_seed_floor: {low: 0.24, high: 0.60}
    cohesion_energy: {low: 0.0, high: 30000.0}
  design: {type: pb, runs: 12, seed: 11}
  alpha: 0.10
  max_factors: 2
# Steepest ascent toward 41.41 deg on the kept factors, inside physical limits.
ascent:
  steps: 3
  limits:
    mu_seed_seed: {low: 0.10, high: 0.80}
    rr_seed_seed: {low: 0.0, high: 0.20}
    mu_seed_wall: {low: 0.10, high: 0.80}
    mu_seed_floor: {low: 0.10, high: 0.80}
    rr_seed_wall: {low: 0.0, high: 0.30}
    e_seed_seed: {low: 0.10, high: 0.90}
    e_seed_wall: {low: 0.10, high: 0.90}
    cohesion_energy: {low: 0.0, high: 60000.0}
# Rotatable CCD around the best ascent step, 3 replicated centre points (independent seeds).
surface:
  design: {type: ccd, center: 3, alpha: rotatable, seed: 3}
  model: quadratic
  alpha: 0.05
  reduce: hierarchical
  pick: center
# No refinement with real runs here: one run scatters by ~6 deg (SD) near the target, so
# secant steps on single runs (or pairs) chase noise (docs/stacking.md). The runs go to
# verification.
verify:
  replicates: 6
  tolerance: 0.02
paper:
  mu_seed_seed: 0.644
  rr_seed_seed: 0.062
