# The paper's case with the paper's HLC as written (E18-E22), at the paper's rates.
name: paper-literal
description: " paper's deck motion, paper's HLC as written, dT_H = 0.2 s, dT_L = 0.02 s"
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
  tension_pref_N: 50
output:
  rate_hz: 50
metrics:
  settle_s: 4
