name: fall
test: deck
template: fall.in.j2
parameters:
  n_atoms: {default: 20, low: 1, high: 500, integer: true}
  friction: {default: 0.5, low: 0.0, high: 1.0}
  restitution: {default: 0.5, low: 0.05, high: 0.95}
  steps: {default: 20000, low: 1, high: 10000000, integer: true}
  random_seed: {default: 10007, low: 10001, high: 1000000, integer: true}
  random_seed_2: {default: 10009, low: 10001, high: 1000000, integer: true}
  random_seed_3: {default: 10037, low: 10001, high: 1000000, integer: true}
factors:
  friction: {low: 0.2, high: 0.8}
design: {type: full, levels: 2, seed: 1}
responses:
  kinetic_energy: {source: thermo, column: KinEng, reduce: last}
  pile_top: {source: table, file: state.txt, column: ztop, reduce: last}
run: {timeout_s: 120, retries: 0}
