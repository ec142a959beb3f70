# The paper's case with the paper's HLC as written (E18-E22), at the paper's rates.
name: paper-literal
description: paper's deck motion, paper's HLC as written, dT_H = 0.2 s, dT_L = 0.02 s
sim:
  duration_s: 20
  dt_s: 0.02
ship:
  kind: paper
controller:
  hlc: paper
  dt_llc_s: 0.02
  dt_hlc_s: 0.2
  h_d_m: 2.0
  tension_pref_N: 50    # preference, weights and gains as in the paper case
  weight_tension: 0.003
  weight_x_d: 1
  weight_y_d: 1
  attitude:
    kp_per_s2: [9, 9, 9]
    kd_per_s: [6, 6, 6]
output:
  rate_hz: 50
metrics:
  settle_s: 4
