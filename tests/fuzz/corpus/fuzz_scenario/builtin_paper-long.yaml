# The paper case for 120 s with the x/y hold: a bounded attitude offset from the deck
# steers the helicopter back over the anchor (controller.xy_hold; README, x/y hold).
name: paper-long
description: paper case for 120 s with the x/y hold (attitude offset <= 0.2 deg)
sim:
  duration_s: 120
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
  xy_hold:
    max_offset_deg: 0.2  # the design's main parameter: attitude error traded for position
    kp_per_s2: 0.25
    kd_per_s: 1.0
output:
  rate_hz: 50
metrics:
  settle_s: 4
