# Sensitivity of the stacking angle to seed shape and box size at the calibrated point
# (results/friction/calibration.json of `make calibrate-friction`, 12 Dec 2026), one change at
# a time (seed shape, box depth at a fixed seed count, seed count with the box sized to it)
# against the chain's own verification runs (11 stations, box 3 seed lengths deep).
# Run: .venv/bin/ricecal run experiments/friction-sensitivity.yaml --out results/friction-sensitivity
# (10 runs, about 15 min on 2 cores; round K of docs/stacking.md)
name: friction_sensitivity
test: stacking
fixed: {rr_seed_seed: 0.0780, cohesion_energy: 36861.0}
factors:
  seed_spheres: {low: 7, high: 15}
  box_depth_seeds: {low: 2.0, high: 4.5}
  n_seeds: {low: 600, high: 1000}
design:
  type: points
  points:
    - {seed_spheres: 7, box_depth_seeds: 3.0, n_seeds: 600}    # coarser seed: 0.41 mm waists
    - {seed_spheres: 15, box_depth_seeds: 3.0, n_seeds: 600}   # finer seed: 0.06 mm waists
    - {seed_spheres: 11, box_depth_seeds: 2.0, n_seeds: 600}   # narrower box, taller bed
    - {seed_spheres: 11, box_depth_seeds: 4.5, n_seeds: 600}   # deeper box, lower bed
    - {seed_spheres: 11, box_depth_seeds: 3.0, n_seeds: 1000}  # the paper's 1000 seeds
replicates: 2
run: {timeout_s: 1800, retries: 1}
