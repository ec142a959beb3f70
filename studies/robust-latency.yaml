# Study: latency on the robust autopilot on sensors (issue 13, item 4).
# Asks: with every sensor's latency and the loop's (controller.latency_s) at the same L,
#   0 ... 0.1 s, does the robust formulation hold the measured bounds, with its sensor-age
#   compensation (controller.robust.compensate_sensor_latency) and without? The issue
#   asks 20 ms to pass and 50 ms to keep the attitude within 1 deg. (latency.yaml asks
#   today's autopilot the sensors' part alone.)
# Case: paper-measured (20 s, default sensors through the navigator), controller.hlc robust,
#   its attitude gains 25 s^-2 and 10 s^-1 since 2026-12-17.
# Size: 6 latencies x 2 x the tension plan off and on x 20 seeds = 480 runs.
# Run:  build/tetherland sweep studies/robust-latency.yaml --db /tmp/robust-latency.sqlite --jobs 2
# Pass: the measured bounds: attitude <= 1 deg per axis, |z - z_d| <= 3 cm,
#   |x - x_S| <= 0.4 m, |y - y_S| <= 0.2 m over t >= 4 s.

name: robust-latency
base: paper-measured
set:
  controller.hlc: robust
  controller.robust.moment_observer_hz: 4   # as paper-robust since 2026-12-18 (docs/robust.md)
  controller.attitude.kp_per_s2: [25, 25, 25]   # the robust autopilot's attitude loop since 2026-12-17
  controller.attitude.kd_per_s: [10, 10, 10]    # (docs/robust.md, "The attitude loop"); 9, 6 before
vary:
  sensing.ahrs_euler.latency_s: {grid: [0, 0.02, 0.04, 0.06, 0.08, 0.1]}
  sensing.gnss_position.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  sensing.gnss_velocity.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  sensing.body_rates.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  sensing.cable_length.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  sensing.cable_angles_heli.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  sensing.cable_angles_deck.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  sensing.ship_heading.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  controller.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  controller.robust.compensate_sensor_latency: {grid: [true, false]}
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
