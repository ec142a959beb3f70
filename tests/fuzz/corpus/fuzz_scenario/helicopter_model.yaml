helicopter:
  m: 8.2
  tau_f: 0.1
  r_hc_m: [0, 0, 0.4]
controller:
  model:
    Xa: -9
  limits:
    dcol_min: -2
    tension_max_N: 200
