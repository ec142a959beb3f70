# Study: where the tension plan starts on sensors (issue 13, item 5).
# Asks: on measured sensors at noise x1 and x2, does starting each plan from its last
#   prediction of the state moved half way to the navigator's estimate
#   (controller.robust.tension_plan.state_gain 0.5, the default) hold the bounds on more
#   seeds than starting from the estimate itself (1, as before)?
#   Campaign seed 2001: not robust-noise's (1), nor the trial's the gain was chosen on
#   (1001); common_seeds: both gains fly the same 100 seeds (paired).
# Case: paper-measured (20 s, default sensors through the navigator), controller.hlc robust,
#   the tension plan on.
# Size: 2 noise levels x 2 gains x 100 seeds = 400 runs.
# Run:  build/tetherland sweep studies/robust-plan-state-noise.yaml --db /tmp/robust-plan-state-noise.sqlite --jobs 2
# Pass: the measured bounds: attitude <= 1 deg per axis, |z - z_d| <= 3 cm,
#   |x - x_S| <= 0.4 m, |y - y_S| <= 0.2 m over t >= 4 s.

name: robust-plan-state-noise
base: paper-measured
set:
  controller.hlc: robust
  controller.robust.tension_plan.enabled: true
vary:
  sensing.noise_scale: {grid: [1, 2]}
  controller.robust.tension_plan.state_gain: {grid: [1, 0.5]}
seeds: 100
common_seeds: true
seed: 2001
pass:
  max_abs_att_err_deg_phi: 1.0
  max_abs_att_err_deg_theta: 1.0
  max_abs_att_err_deg_psi: 1.0
  max_abs_z_err_m: 0.03
  max_abs_x_rel_m: 0.4
  max_abs_y_rel_m: 0.2
