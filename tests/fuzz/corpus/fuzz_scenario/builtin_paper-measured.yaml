# The paper's case flown on measurements: the controller sees only what the default
# sensors (RTK GNSS, tactical AHRS and gyros, winch encoder, cable-angle encoders at both
# ends, the ship's gyrocompass) and the navigator's filters make of them (README, Sensing).
name: paper-measured
description: paper case on default sensors through the navigator (E14, E15, deck filter)
seed: 1
sim:
  duration_s: 20
  dt_s: 0.02
ship:
  kind: paper
controller:
  hlc: transient_aware
  dt_llc_s: 0.02
  dt_hlc_s: 0.02
  h_d_m: 2.0
  tension_pref_N: 50
  weight_tension: 0.003
  weight_x_d: 1
  weight_y_d: 1
  attitude:
    kp_per_s2: [9, 9, 9]
    kd_per_s: [6, 6, 6]
sensing:
  mode: measured       # the sensors' defaults: README, Sensing
estimation:
  deck:
    num_modes: 1
    initial_freq_hz: [0.45]  # 10% below the deck's 0.5 Hz: the filter has to find it
output:
  rate_hz: 50
metrics:
  settle_s: 4
