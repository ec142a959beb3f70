# Study: the model-error estimator's forgetting and its translation filter, with latency (issue 13, item 4).
# Asks: as robust-estimator-noise, with every sensor's latency and the loop's at 20 and
#   40 ms (as robust-latency, compensated). Campaign seed 3001, common_seeds (paired).
# Case: paper-measured (20 s, default sensors through the navigator), controller.hlc robust,
#   the tension plan on, controller.robust.compensate_sensor_latency true.
# Size: 2 latencies x 2 x 2 estimator arms x 100 seeds = 800 runs.
# Run:  build/tetherland sweep studies/robust-estimator-latency.yaml --db /tmp/robust-estimator-latency.sqlite --jobs 2
#       build/tetherland stats /tmp/robust-estimator-latency.sqlite --by controller.robust.translation_filter_hz --by controller.latency_s
# Pass: the measured bounds: attitude <= 1 deg per axis, |z - z_d| <= 3 cm,
#   |x - x_S| <= 0.4 m, |y - y_S| <= 0.2 m over t >= 4 s.

name: robust-estimator-latency
base: paper-measured
set:
  controller.hlc: robust
  controller.robust.tension_plan.enabled: true
  controller.robust.compensate_sensor_latency: true
vary:
  sensing.ahrs_euler.latency_s: {grid: [0.02, 0.04]}
  sensing.gnss_position.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  sensing.gnss_velocity.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  sensing.body_rates.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  sensing.cable_length.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  sensing.cable_angles_heli.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  sensing.cable_angles_deck.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  sensing.ship_heading.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  controller.latency_s: {same_as: sensing.ahrs_euler.latency_s}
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
