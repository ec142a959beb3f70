# Study: today's autopilot on the truth plant (issue 11): paper-real over seeds.
# Asks: does the autopilot, designed on the paper's plant, hold the deck on the plant it
#   would fly: the flapping rotor and stabilizer bar through servos, the elastic tether
#   and its winch, the default sensors through the navigator, 20 ms of loop latency?
# Case: paper-real (120 s, measured), 20 seeds (the sensors' draws).
# Size: 2 autopilots x 20 seeds = 40 runs (about 70 ms each on the transient-aware one).
# Run:  build/tetherland sweep studies/paper-real.yaml --db /tmp/paper-real.sqlite --jobs 2
#       build/tetherland stats /tmp/paper-real.sqlite
# Pass: the bounds the project states for measured runs (as latency.yaml): attitude
#   error <= 1 deg per axis, |z - z_d| <= 3 cm, |x - x_S| <= 0.4 m, |y - y_S| <= 0.2 m,
#   over t >= 4 s against the true deck.

name: paper-real
base: paper-real
vary:
  # the autopilot the built-in flew until 2026-12-17, and the robust one it flies now
  controller.hlc: {grid: [transient_aware, robust]}
seeds: 20
common_seeds: true   # both autopilots on the same seeds: the first arm's runs as before
seed: 1
pass:
  max_abs_att_err_deg_phi: 1.0
  max_abs_att_err_deg_theta: 1.0
  max_abs_att_err_deg_psi: 1.0
  max_abs_z_err_m: 0.03
  max_abs_x_rel_m: 0.4
  max_abs_y_rel_m: 0.2
