controller:
  llc:
    kp_per_s2: &g [16, 16, 25]
    kd_per_s: *g
  attitude: &att
    kp_per_s2: [9, 9, 9]
    kd_per_s: [6, 6, 6]
