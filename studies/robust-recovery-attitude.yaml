# Study: recovery from an attitude error (issue 13, item 6).
# Asks: engaged 20 deg off the deck in roll, pitch or yaw (either sign), over the anchor,
#   is paper-robust back within the paper's bounds by 10 s, with the x/y hold's capture off
#   (before) and on (paper-robust's, after)?
# Case: paper-robust (60 s, truth), initial.euler_rad at the error.
# Size: 6 attitudes x capture off and on = 12 runs.
# Run:  build/tetherland sweep studies/robust-recovery-attitude.yaml --db /tmp/robust-recovery-attitude.sqlite --jobs 2
# Pass: the paper's bounds over t >= 10 s.

name: robust-recovery-attitude
base: paper-robust
set:
  metrics.settle_s: 10
vary:
  initial.euler_rad: {grid: [[0.3490658504, 0, 0], [-0.3490658504, 0, 0], [0, 0.3490658504, 0], [0, -0.3490658504, 0], [0, 0, 0.3490658504], [0, 0, -0.3490658504]]}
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
