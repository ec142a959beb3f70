# Study: sensor latency on the robust autopilot, one sensor at a time (issue 13, item 4;
#   latency-per-sensor.yaml asks the same of today's autopilot).
# Asks: which sensor's latency matters? Each sensor's latency_s over 0 ... 0.1 s (whole
#   steps of sim.dt_s = 0.02 s) on its own, the other sensors at their defaults
#   (grid_mode: one_at_a_time; the columns grid_key, grid_value name the moved sensor).
# Case: paper-measured (20 s, default sensors through the navigator), controller.hlc robust,
#   its attitude gains 25 s^-2 and 10 s^-1 since 2026-12-17.
# Size: 8 sensors x 5 latencies x 20 seeds = 800 runs.
# Run:  build/tetherland sweep studies/robust-latency-per-sensor.yaml --db /tmp/robust-latency-per-sensor.sqlite --jobs 2
#       build/tetherland stats /tmp/robust-latency-per-sensor.sqlite --by grid_key --by grid_value
# Pass: the bounds the project states for measured runs (README "Headline results",
#   docs/results.md), over t >= 4 s against the true deck: attitude error <= 1 deg per
#   axis, |z - z_d| <= 3 cm; and the paper's excursions |x - x_S| <= 0.4 m,
#   |y - y_S| <= 0.2 m, which the project already reports as exceeded on measurements
#   (y 0.16-0.29 m over seeds 1-20): the y bound is kept because it is the paper's, and
#   docs/studies.md gives each bound's own pass count so it does not hide the others.

name: robust-latency-per-sensor
base: paper-measured
set:
  controller.hlc: robust
  controller.attitude.kp_per_s2: [25, 25, 25]   # the robust autopilot's attitude loop since 2026-12-17
  controller.attitude.kd_per_s: [10, 10, 10]    # (docs/robust.md, "The attitude loop"); 9, 6 before
grid_mode: one_at_a_time
vary:
  sensing.gnss_position.latency_s: {grid: [0, 0.02, 0.04, 0.06, 0.1]}
  sensing.gnss_velocity.latency_s: {grid: [0, 0.02, 0.04, 0.06, 0.1]}
  sensing.ahrs_euler.latency_s: {grid: [0, 0.02, 0.04, 0.06, 0.1]}
  sensing.body_rates.latency_s: {grid: [0, 0.02, 0.04, 0.06, 0.1]}
  sensing.cable_length.latency_s: {grid: [0, 0.02, 0.04, 0.06, 0.1]}
  sensing.cable_angles_heli.latency_s: {grid: [0, 0.02, 0.04, 0.06, 0.1]}
  sensing.cable_angles_deck.latency_s: {grid: [0, 0.02, 0.04, 0.06, 0.1]}
  sensing.ship_heading.latency_s: {grid: [0, 0.02, 0.04, 0.06, 0.1]}
seeds: 20
seed: 1
pass:
  max_abs_att_err_deg_phi: 1.0
  max_abs_att_err_deg_theta: 1.0
  max_abs_att_err_deg_psi: 1.0
  max_abs_z_err_m: 0.03
  max_abs_x_rel_m: 0.4
  max_abs_y_rel_m: 0.2
