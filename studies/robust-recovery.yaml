# Study: recovery from an offset (issue 13, item 6).
# Asks: engaged 1, 2 or 3 m from the anchor in 8 directions, is paper-robust back within
#   the paper's bounds by 10 s (the bounds over t >= 10 s), with the x/y hold's capture
#   (controller.xy_hold.capture) off (before) and on (paper-robust's, after)?
# Case: paper-robust (60 s, truth), initial.position_m at the offset, h_d below it.
# Size: 24 offsets x capture off and on = 48 runs.
# Run:  build/tetherland sweep studies/robust-recovery.yaml --db /tmp/robust-recovery.sqlite --jobs 2
# Pass: the paper's bounds over t >= 10 s.

name: robust-recovery
base: paper-robust
set:
  metrics.settle_s: 10
vary:
  initial.position_m: {grid: [[1, 0, -2], [0.707, 0.707, -2], [0, 1, -2], [-0.707, 0.707, -2], [-1, 0, -2], [-0.707, -0.707, -2], [0, -1, -2], [0.707, -0.707, -2], [2, 0, -2], [1.414, 1.414, -2], [0, 2, -2], [-1.414, 1.414, -2], [-2, 0, -2], [-1.414, -1.414, -2], [0, -2, -2], [1.414, -1.414, -2], [3, 0, -2], [2.121, 2.121, -2], [0, 3, -2], [-2.121, 2.121, -2], [-3, 0, -2], [-2.121, -2.121, -2], [0, -3, -2], [2.121, -2.121, -2]]}
  controller.xy_hold.capture.max_offset_deg: {grid: [0, 8]}
seeds: 1
seed: 1
pass:
  max_abs_att_err_deg_phi: 0.5
  max_abs_att_err_deg_theta: 0.5
  max_abs_att_err_deg_psi: 0.5
  max_abs_z_err_m: 0.01
  max_abs_x_rel_m: 0.4
  max_abs_y_rel_m: 0.2
