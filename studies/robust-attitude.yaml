# Study: the robust autopilot's attitude loop on sensors (issue 13, items 4 and 5).
# Asks: the robust autopilot inherited the paper's attitude gains (E20: kp 9 s^-2, kd 6
#   s^-1, 3 rad/s). Its model-error estimator leaves a residual moment that such a loop
#   turns into attitude error (a steady 1.3 rad/s^2 is 8 deg). Do 25 s^-2 and 10 s^-1
#   (5 rad/s, critically damped) hold the measured bounds under noise x1, x2, x4 and
#   under every sensor's latency and the loop's at 0, 20, 40, 60 ms? The issue asks noise
#   x1 and x2 to pass on every seed, x4 and 50 ms to keep the attitude within 1 deg, and
#   20 ms to pass (docs/robust.md, "The attitude loop").
# Case: paper-measured (20 s, default sensors through the navigator) on the robust
#   autopilot with its tension plan; kp and kd each at the paper's value (before) and the
#   robust built-ins' since 2026-12-17, chosen on campaign seed 1001 over 9, 16, 25, 36
#   and 64 s^-2 (kd = 2 sqrt(kp)). This study is on seed 1.
# Size: 2 kp x 2 kd x 3 noise levels x 4 latencies x 20 seeds = 960 runs.
# Run:  build/tetherland sweep studies/robust-attitude.yaml --db /tmp/robust-attitude.sqlite --jobs 2
#       build/tetherland stats /tmp/robust-attitude.sqlite --by controller.attitude.kp_per_s2[0] --by sensing.noise_scale
# Pass: the measured bounds: attitude <= 1 deg per axis, |z - z_d| <= 3 cm,
#   |x - x_S| <= 0.4 m, |y - y_S| <= 0.2 m over t >= 4 s.

name: robust-attitude
base: paper-measured
set:
  controller.hlc: robust
  controller.robust.tension_plan.enabled: true
vary:
  controller.attitude.kp_per_s2: {grid: [[9, 9, 9], [25, 25, 25]]}
  controller.attitude.kd_per_s: {grid: [[6, 6, 6], [10, 10, 10]]}
  sensing.noise_scale: {grid: [1, 2, 4]}
  sensing.ahrs_euler.latency_s: {grid: [0, 0.02, 0.04, 0.06]}
  sensing.gnss_position.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  sensing.gnss_velocity.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  sensing.body_rates.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  sensing.cable_length.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  sensing.cable_angles_heli.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  sensing.cable_angles_deck.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  sensing.ship_heading.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  controller.latency_s: {same_as: sensing.ahrs_euler.latency_s}
seeds: 20
common_seeds: true
seed: 1
pass:
  max_abs_att_err_deg_phi: 1.0
  max_abs_att_err_deg_theta: 1.0
  max_abs_att_err_deg_psi: 1.0
  max_abs_z_err_m: 0.03
  max_abs_x_rel_m: 0.4
  max_abs_y_rel_m: 0.2
