# Study: items 5 and 4 on 100 seeds no design choice saw, at the robust built-ins' attitude
#   gains (issue 13).
# Asks: robust-attitude's 20 seeds pass noise x1 and x2 and 20 and 40 ms on every seed at
#   kp 25 s^-2, kd 10 s^-1 (docs/robust.md, "The attitude loop"). On 100 other seeds
#   (campaign seed 4001), how many do, and does x4 keep the attitude within 1 deg?
# Case: paper-measured (20 s, default sensors through the navigator) on the robust
#   autopilot with its tension plan and the built-ins' attitude gains; every sensor's
#   latency and the loop's at L.
# Size: 3 noise levels x 3 latencies x 100 seeds = 900 runs.
# Run:  build/tetherland sweep studies/robust-attitude-100.yaml --db /tmp/robust-attitude-100.sqlite --jobs 2
#       build/tetherland stats /tmp/robust-attitude-100.sqlite --by sensing.noise_scale --by controller.latency_s
# Pass: the measured bounds: attitude <= 1 deg per axis, |z - z_d| <= 3 cm,
#   |x - x_S| <= 0.4 m, |y - y_S| <= 0.2 m over t >= 4 s.

name: robust-attitude-100
base: paper-measured
set:
  controller.hlc: robust
  controller.robust.moment_observer_hz: 4   # as paper-robust since 2026-12-18 (docs/robust.md)
  controller.robust.tension_plan.enabled: true
  controller.attitude.kp_per_s2: [25, 25, 25]
  controller.attitude.kd_per_s: [10, 10, 10]
vary:
  sensing.noise_scale: {grid: [1, 2, 4]}
  sensing.ahrs_euler.latency_s: {grid: [0, 0.02, 0.04]}
  sensing.gnss_position.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  sensing.gnss_velocity.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  sensing.body_rates.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  sensing.cable_length.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  sensing.cable_angles_heli.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  sensing.cable_angles_deck.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  sensing.ship_heading.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  controller.latency_s: {same_as: sensing.ahrs_euler.latency_s}
seeds: 100
common_seeds: true
seed: 4001
pass:
  max_abs_att_err_deg_phi: 1.0
  max_abs_att_err_deg_theta: 1.0
  max_abs_att_err_deg_psi: 1.0
  max_abs_z_err_m: 0.03
  max_abs_x_rel_m: 0.4
  max_abs_y_rel_m: 0.2
