# Study: the model-error estimator's memory over sea state 3 (issue 13, item 8).
# Asks: with a 5 s memory (controller.robust.memory_s, the default), shorter than one period
#   of a deck at 0.17 Hz, the estimator drifts along the directions a slow heave does not
#   tell apart (the z force offset to its 3 m/s^2 bound against the collective's
#   effectiveness at +50%, the tail's at +50%), and the height and the yaw leave their
#   bounds (docs/robust.md, "The sea"). Does a memory of 20 s, three deck periods, keep them?
# Case: the built-in sea-state-3 (measured, the tension plan on; memory_s 20 since
#   2026-12-17), memory_s 5 (before) and 20. The value was chosen on campaign seed 1001
#   over 5, 10, 20 and 40 s; this study is on seed 1.
# Size: 2 memories x 20 seeds = 40 runs of 300 s.
# Run:  build/tetherland sweep studies/robust-sea-memory.yaml --db /tmp/robust-sea-memory.sqlite --jobs 2
#       build/tetherland stats /tmp/robust-sea-memory.sqlite --by controller.robust.memory_s
# Pass: item 8's bounds: attitude <= 1 deg per axis, |z - z_d| <= 3 cm, excursion_ratio
#   <= 1.25 over t >= 4 s.

name: robust-sea-memory
base: sea-state-3
vary:
  controller.robust.memory_s: {grid: [5, 20]}
seeds: 20
common_seeds: true
seed: 1
pass:
  max_abs_att_err_deg_phi: 1.0
  max_abs_att_err_deg_theta: 1.0
  max_abs_att_err_deg_psi: 1.0
  max_abs_z_err_m: 0.03
  excursion_ratio: 1.25
