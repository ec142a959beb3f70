# Study: item 4's 50 ms on 100 seeds no design choice saw, with the moment observer and
#   without (issue 13).
# Asks: with the moment observer at 4 Hz (chosen on robust-observer's seeds; docs/robust.md,
#   "The moment observer on the paper's deck"), 50 ms of latency holds the attitude within
#   1 deg on robust-latency-fine's 20 seeds. Does it on 100 others (campaign seed 3001), and
#   how many did without it?
# Case: robust-latency-fine's at the robust built-ins' attitude gains (paper-measured, 20 s,
#   default sensors, the robust autopilot with its tension plan, a 10 ms tick), every
#   sensor's latency and the loop's at 50 ms.
# Size: 2 corners x 100 seeds = 200 runs.
# Run:  build/tetherland sweep studies/robust-latency-50.yaml --db /tmp/robust-latency-50.sqlite --jobs 2
#       build/tetherland stats /tmp/robust-latency-50.sqlite --by controller.robust.moment_observer_hz
# Pass: the measured bounds: attitude <= 1 deg per axis, |z - z_d| <= 3 cm,
#   |x - x_S| <= 0.4 m, |y - y_S| <= 0.2 m over t >= 4 s.

name: robust-latency-50
base: paper-measured
set:
  controller.hlc: robust
  controller.robust.tension_plan.enabled: true
  controller.attitude.kp_per_s2: [25, 25, 25]
  controller.attitude.kd_per_s: [10, 10, 10]
  sim.dt_s: 0.01
  controller.dt_llc_s: 0.01
  controller.dt_hlc_s: 0.01
  sensing.ahrs_euler.latency_s: 0.05
  sensing.gnss_position.latency_s: 0.05
  sensing.gnss_velocity.latency_s: 0.05
  sensing.body_rates.latency_s: 0.05
  sensing.cable_length.latency_s: 0.05
  sensing.cable_angles_heli.latency_s: 0.05
  sensing.cable_angles_deck.latency_s: 0.05
  sensing.ship_heading.latency_s: 0.05
  controller.latency_s: 0.05
vary:
  controller.robust.moment_observer_hz: {grid: [0, 4]}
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
