# Study: the truth plant's parts (issue 11), one at a time and together.
# Asks: what does each thing the design left out do to today's autopilot, on the paper's
#   case with the true state: the flapping rotor and stabilizer bar (plant.rotor), the
#   servos (plant.servos.enabled), the elastic tether and its winch (plant.cable)?
# Case: paper-long (transient-aware HLC, x/y hold) for 60 s, mode truth (nothing is drawn:
#   one run per point); the plant on the elastic cable's integrator (Dormand-Prince 5(4)
#   in steps of at most 10 ms, tolerance 1e-4, as paper-winch) for every point, so the
#   points differ in their parts alone. The autopilot maps
#   its flapping to cyclic through its model's static gain on the flapping rotor (the
#   default there), E1's identity on the quasi-static one.
# Size: 2 rotors x 2 servo settings x 2 cables = 8 runs.
# Run:  build/tetherland sweep studies/truth-plant.yaml --db /tmp/truth-plant.sqlite --jobs 2
#       build/tetherland stats /tmp/truth-plant.sqlite --by plant.rotor --by plant.cable
# Pass: the paper's bounds as in deck-envelope.yaml (attitude error <= 0.5 deg per axis,
#   |z - z_d| <= 1 cm, |x - x_S| <= 0.4 m, |y - y_S| <= 0.2 m, over t >= 4 s).

name: truth-plant
base: paper-long
set:
  sim.duration_s: 60
  sim.plant_integrator: dopri5
  sim.plant_substeps: 2
  sim.plant_tolerance: 1e-4
vary:
  plant.rotor: {grid: [quasi_static, flapping]}
  plant.servos.enabled: {grid: [false, true]}
  plant.cable: {grid: [ideal, elastic]}
seeds: 1
seed: 1
pass:
  max_abs_att_err_deg_phi: 0.5
  max_abs_att_err_deg_theta: 0.5
  max_abs_att_err_deg_psi: 0.5
  max_abs_z_err_m: 0.01
  max_abs_x_rel_m: 0.4
  max_abs_y_rel_m: 0.2
