# Study: the model-error estimator's forgetting and its translation filter, on sensors (issue 13, item 5).
# Asks: does forgetting toward the prior (controller.robust.stabilized_forgetting) and a
#   3 Hz low-pass on both sides of the translation regressions
#   (controller.robust.translation_filter_hz), each alone and both (the defaults since
#   2026-12-17), hold the bounds on more seeds than the estimator before (false, 0)?
#   Campaign seed 3001: neither the seeds the design was chosen on (robust-noise's 1,
#   robust-plan-state-*'s 2001) nor any other study's; common_seeds: the four arms fly the
#   same 100 seeds (paired).
# Case: paper-measured (20 s, default sensors through the navigator), controller.hlc robust,
#   the tension plan on, at noise x1, x2 and x4.
# Size: 3 noises x 2 x 2 estimator arms x 100 seeds = 1200 runs.
# Run:  build/tetherland sweep studies/robust-estimator-noise.yaml --db /tmp/robust-estimator-noise.sqlite --jobs 2
#       build/tetherland stats /tmp/robust-estimator-noise.sqlite --by controller.robust.translation_filter_hz --by sensing.noise_scale
# Pass: the measured bounds: attitude <= 1 deg per axis, |z - z_d| <= 3 cm,
#   |x - x_S| <= 0.4 m, |y - y_S| <= 0.2 m over t >= 4 s.

name: robust-estimator-noise
base: paper-measured
set:
  controller.hlc: robust
  controller.robust.tension_plan.enabled: true
vary:
  sensing.noise_scale: {grid: [1, 2, 4]}
  controller.robust.stabilized_forgetting: {grid: [false, true]}
  controller.robust.translation_filter_hz: {grid: [0, 3]}
seeds: 100
common_seeds: true
seed: 3001
pass:
  max_abs_att_err_deg_phi: 1.0
  max_abs_att_err_deg_theta: 1.0
  max_abs_att_err_deg_psi: 1.0
  max_abs_z_err_m: 0.03
  max_abs_x_rel_m: 0.4
  max_abs_y_rel_m: 0.2
