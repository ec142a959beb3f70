# Study: sensor noise on the robust autopilot (issue 13, item 5).
# Asks: on measured sensors at noise x1, x2 and x4 (sensing.noise_scale), how many of 20
#   seeds does the robust formulation hold within the measured bounds? (noise asks the same
#   of today's autopilot over 100 seeds.)
# Case: paper-measured (20 s, default sensors through the navigator) with controller.hlc
#   robust (its attitude gains 25 s^-2 and 10 s^-1 since 2026-12-17), its tension plan off (before) and on (after).
# Size: 3 noise levels x the tension plan off and on x 20 seeds = 120 runs.
# Run:  build/tetherland sweep studies/robust-noise.yaml --db /tmp/robust-noise.sqlite --jobs 2
# Pass: the measured bounds: attitude <= 1 deg per axis, |z - z_d| <= 3 cm,
#   |x - x_S| <= 0.4 m, |y - y_S| <= 0.2 m over t >= 4 s.

name: robust-noise
base: paper-measured
set:
  controller.hlc: robust
  controller.robust.moment_observer_hz: 4   # as paper-robust since 2026-12-18 (docs/robust.md)
  controller.attitude.kp_per_s2: [25, 25, 25]   # the robust autopilot's attitude loop since 2026-12-17
  controller.attitude.kd_per_s: [10, 10, 10]    # (docs/robust.md, "The attitude loop"); 9, 6 before
vary:
  sensing.noise_scale: {grid: [1, 2, 4]}
  controller.robust.tension_plan.enabled: {grid: [false, true]}
seeds: 20
seed: 1
pass:
  max_abs_att_err_deg_phi: 1.0
  max_abs_att_err_deg_theta: 1.0
  max_abs_att_err_deg_psi: 1.0
  max_abs_z_err_m: 0.03
  max_abs_x_rel_m: 0.4
  max_abs_y_rel_m: 0.2
