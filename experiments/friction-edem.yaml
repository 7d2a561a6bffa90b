# The friction chain with EDEM's own rolling-friction model between seeds (the paper used
# EDEM): the torque rr_seed_seed F_n R against each seed's own spin, R from the contact to
# the seed's centre of mass, applied by the ricecal-bond driver (rolling_model: edem;
# docs/stacking.md rounds W and X). Every LIGGGHTS rolling model brakes the relative spin of
# the two spheres instead, and with it the default chain's piles plateau near 38 deg
# (round S). Walls and floor keep LIGGGHTS' epsd2 with EDEM's lever, as in the default.
# The torque may stop a seed's spin in one step but never reverse any component of it in the
# seed's principal frame (rolling_cap 1, the deck default; round X).
# Run: .venv/bin/ricecal calibrate experiments/friction-edem.yaml
extends: friction.yaml
name: friction_edem
output: results/friction-edem
fixed:
  rolling_model: edem
