# Study: 50 ms of latency on the robust autopilot, at a 10 ms tick (issue 13, item 4).
# Asks: the issue asks 50 ms of latency (controller.latency_s plus the sensors') to keep
#   the attitude within 1 deg. 50 ms is not a whole number of the 20 ms ticks the other
#   latency studies run at, so this one runs the simulation, the LLC and the HLC at 10 ms.
#   Does the robust autopilot, at the paper's attitude gains (9 s^-2, 6 s^-1) and at the
#   robust built-ins' (25, 10; docs/robust.md, "The attitude loop"), keep it at every
#   latency from 20 to 60 ms?
# Case: paper-measured (20 s, default sensors through the navigator) on the robust
#   autopilot with its tension plan and its sensor-age compensation, sim.dt_s,
#   controller.dt_llc_s and dt_hlc_s 0.01; every sensor's latency and the loop's at L; kp
#   and kd each at both values.
# Size: 2 kp x 2 kd x 5 latencies x 20 seeds = 400 runs.
# Run:  build/tetherland sweep studies/robust-latency-fine.yaml --db /tmp/robust-latency-fine.sqlite --jobs 2
#       build/tetherland stats /tmp/robust-latency-fine.sqlite --by controller.attitude.kp_per_s2[0] --by controller.latency_s
# Pass: the measured bounds: attitude <= 1 deg per axis, |z - z_d| <= 3 cm,
#   |x - x_S| <= 0.4 m, |y - y_S| <= 0.2 m over t >= 4 s.

name: robust-latency-fine
base: paper-measured
set:
  controller.hlc: robust
  controller.robust.moment_observer_hz: 4   # as paper-robust since 2026-12-18 (docs/robust.md)
  controller.robust.tension_plan.enabled: true
  sim.dt_s: 0.01
  controller.dt_llc_s: 0.01
  controller.dt_hlc_s: 0.01
vary:
  controller.attitude.kp_per_s2: {grid: [[9, 9, 9], [25, 25, 25]]}
  controller.attitude.kd_per_s: {grid: [[6, 6, 6], [10, 10, 10]]}
  sensing.ahrs_euler.latency_s: {grid: [0.02, 0.03, 0.04, 0.05, 0.06]}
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
