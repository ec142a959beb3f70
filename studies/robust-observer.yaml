# Study: the moment observer on the paper's deck on sensors: where it was chosen (issue 13,
#   items 4 and 5).
# Asks: the moment observer (controller.robust.moment_observer_hz) was made for gusty's
#   turbulence (docs/robust.md, "The air"). On the paper's deck through the default sensors,
#   does it lower the attitude error at noise x1, x2 and x4 and at 0 to 60 ms of latency, and
#   does it close item 4's 50 ms within 1 deg? Which corner, 4 or 8 Hz? This is where that
#   choice is made: 50 seeds of campaign seed 1001, seen by no other study.
# Case: paper-measured (20 s, default sensors through the navigator) on the robust
#   autopilot with its tension plan and the built-ins' attitude gains, at a 10 ms tick (50 ms
#   is not a whole number of 20 ms ticks); every sensor's latency and the loop's at L.
# Size: 3 corners x 3 noise levels x 4 latencies x 50 seeds = 1,800 runs.
# Run:  build/tetherland sweep studies/robust-observer.yaml --db /tmp/robust-observer.sqlite --jobs 2
#       build/tetherland stats /tmp/robust-observer.sqlite --by controller.robust.moment_observer_hz --by sensing.noise_scale --by controller.latency_s
# Pass: the measured bounds: attitude <= 1 deg per axis, |z - z_d| <= 3 cm,
#   |x - x_S| <= 0.4 m, |y - y_S| <= 0.2 m over t >= 4 s.

name: robust-observer
base: paper-measured
set:
  controller.hlc: robust
  controller.robust.tension_plan.enabled: true
  controller.attitude.kp_per_s2: [25, 25, 25]
  controller.attitude.kd_per_s: [10, 10, 10]
  sim.dt_s: 0.01
  controller.dt_llc_s: 0.01
  controller.dt_hlc_s: 0.01
vary:
  controller.robust.moment_observer_hz: {grid: [0, 4, 8]}
  sensing.noise_scale: {grid: [1, 2, 4]}
  sensing.ahrs_euler.latency_s: {grid: [0, 0.02, 0.05, 0.06]}
  sensing.gnss_position.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  sensing.gnss_velocity.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  sensing.body_rates.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  sensing.cable_length.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  sensing.cable_angles_heli.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  sensing.cable_angles_deck.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  sensing.ship_heading.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  controller.latency_s: {same_as: sensing.ahrs_euler.latency_s}
seeds: 50
common_seeds: true
seed: 1001
pass:
  max_abs_att_err_deg_phi: 1.0
  max_abs_att_err_deg_theta: 1.0
  max_abs_att_err_deg_psi: 1.0
  max_abs_z_err_m: 0.03
  max_abs_x_rel_m: 0.4
  max_abs_y_rel_m: 0.2
