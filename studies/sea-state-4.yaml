# Study: the paper's autopilot over a frigate's deck in sea state 4 (issue 12).
# Asks: how the deck moves (heave, roll, pitch: significant amplitude 2 sigma and mean
#   zero-up-crossing period, summary deck.*) and whether today's autopilot holds the
#   paper's bounds over it, on 20 seeds (each seed its own sea and its own sensor noise).
# Case: the built-in sea-state-4 (measured sensors through the navigator, 300 s).
# Size: 2 autopilots x 20 seeds = 40 runs.
# Run:  build/tetherland sweep studies/sea-state-4.yaml --db /tmp/sea-state-4.sqlite --jobs 2
#       build/tetherland stats /tmp/sea-state-4.sqlite
# Pass: the paper's bounds as the project states them for measured runs (README,
#   "Headline results"; as latency.yaml), over t >= 4 s against the true deck: attitude
#   error <= 1 deg per axis, |z - z_d| <= 3 cm, |x - x_S| <= 0.4 m, |y - y_S| <= 0.2 m.

name: sea-state-4
base: sea-state-4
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
