# Study: the x/y hold and the height's gains over sea state 4 (issue 13, item 8).
# Asks: sea-state-4 as it flew until 2026-12-17 (the x/y hold off, the LLC's height gains
#   25 s^-2 and 10 s^-1) failed item 8 on 18 of 20 seeds: x, y swung 1-1.3 m on a slow mode
#   of the attitude lock that the tension cannot steer over a deck that is nearly level at
#   the anchor, the attitude leaving 1 deg with it; and the height missed 3 cm, from the
#   heave acceleration's estimate (docs/robust.md, "The sea"). Does each change, and both,
#   bring it within item 8's bounds?
# Case: the built-in sea-state-4 (measured, the tension plan on), each of the three keys at
#   its value before (first) and now (second): 8 arms. The values were chosen on campaign
#   seed 1001; this study is on seed 1, the built-in's own.
# Size: 2 x 2 x 2 arms x 20 seeds = 160 runs of 300 s.
# Run:  build/tetherland sweep studies/robust-sea-hold.yaml --db /tmp/robust-sea-hold.sqlite --jobs 2
#       build/tetherland stats /tmp/robust-sea-hold.sqlite --by controller.xy_hold.max_offset_deg --by controller.llc.kp_per_s2[2]
# Pass: item 8's bounds: attitude <= 1 deg per axis, |z - z_d| <= 3 cm, excursion_ratio
#   <= 1.25 over t >= 4 s.

name: robust-sea-hold
base: sea-state-4
vary:
  controller.xy_hold.max_offset_deg: {grid: [0, 0.5]}
  controller.llc.kp_per_s2: {grid: [[16, 16, 25], [16, 16, 64]]}
  controller.llc.kd_per_s: {grid: [[8, 8, 10], [8, 8, 16]]}
seeds: 20
common_seeds: true
seed: 1
pass:
  max_abs_att_err_deg_phi: 1.0
  max_abs_att_err_deg_theta: 1.0
  max_abs_att_err_deg_psi: 1.0
  max_abs_z_err_m: 0.03
  excursion_ratio: 1.25
