# Study: the robust autopilot against a plant that is off, one parameter at a time (issue 13, item 1).
# Asks: with each Table I parameter and r_hc of the PLANT (helicopter.X) at x0.8 ... x1.2
#   and the autopilot's model (controller.model.X, all set below) at Table I, does
#   paper-robust hold the paper's bounds? The issue asks x0.8 and x1.2; x0.9 and x1.1 show
#   the trend. (mismatch-single varies the model against the plant instead: the same
#   question from the other side, asked of today's autopilot.)
# Case: paper-robust (60 s, the paper's deck, truth mode: nothing is drawn), its tension
#   planned (controller.robust.tension_plan). One at a time, so the plan cannot be a grid
#   here: before it (commit 4c6cd2e) 92 of 110 passed.
# Size: 27 parameters x 4 factors + r_hc_m z at 0.4 and 0.6 m = 110 runs.
# Run:  build/tetherland sweep studies/robust-mismatch-single.yaml --db /tmp/robust-mismatch-single.sqlite --jobs 2
# Pass: the paper's bounds (truth): attitude <= 0.5 deg per axis, |z - z_d| <= 1 cm,
#   |x - x_S| <= 0.4 m, |y - y_S| <= 0.2 m over t >= 4 s.

name: robust-mismatch-single
base: paper-robust
grid_mode: one_at_a_time
seeds: 1
seed: 1
set:
  controller.model.m: 69
  controller.model.Ixx: 5.98
  controller.model.Iyy: 9.99
  controller.model.Izz: 10
  controller.model.Xu: -0.06
  controller.model.Xa: -9.8
  controller.model.Yv: -0.03
  controller.model.Yb: 9.8
  controller.model.Za: -3.0523
  controller.model.Zb: -15.063
  controller.model.Zw: -1.3456
  controller.model.Zr: 0.2222
  controller.model.Zcol: 10.6
  controller.model.Lu: 0.023
  controller.model.Lv: -0.7
  controller.model.Lb: 166
  controller.model.Mu: 1.3
  controller.model.Mv: -1.2
  controller.model.Ma: 82.3
  controller.model.Np: -0.01
  controller.model.Nw: 1.1
  controller.model.Nr: -2.9
  controller.model.Nrfb: -22
  controller.model.Ncol: 4.5
  controller.model.Nped: -103
  controller.model.Kr: 3.1
  controller.model.Krfb: -9.5
  controller.model.r_hc_m: [0, 0, 0.5]
vary:
  helicopter.m: {scale: {grid: [0.8, 0.9, 1.1, 1.2]}}
  helicopter.Ixx: {scale: {grid: [0.8, 0.9, 1.1, 1.2]}}
  helicopter.Iyy: {scale: {grid: [0.8, 0.9, 1.1, 1.2]}}
  helicopter.Izz: {scale: {grid: [0.8, 0.9, 1.1, 1.2]}}
  helicopter.Xu: {scale: {grid: [0.8, 0.9, 1.1, 1.2]}}
  helicopter.Xa: {scale: {grid: [0.8, 0.9, 1.1, 1.2]}}
  helicopter.Yv: {scale: {grid: [0.8, 0.9, 1.1, 1.2]}}
  helicopter.Yb: {scale: {grid: [0.8, 0.9, 1.1, 1.2]}}
  helicopter.Za: {scale: {grid: [0.8, 0.9, 1.1, 1.2]}}
  helicopter.Zb: {scale: {grid: [0.8, 0.9, 1.1, 1.2]}}
  helicopter.Zw: {scale: {grid: [0.8, 0.9, 1.1, 1.2]}}
  helicopter.Zr: {scale: {grid: [0.8, 0.9, 1.1, 1.2]}}
  helicopter.Zcol: {scale: {grid: [0.8, 0.9, 1.1, 1.2]}}
  helicopter.Lu: {scale: {grid: [0.8, 0.9, 1.1, 1.2]}}
  helicopter.Lv: {scale: {grid: [0.8, 0.9, 1.1, 1.2]}}
  helicopter.Lb: {scale: {grid: [0.8, 0.9, 1.1, 1.2]}}
  helicopter.Mu: {scale: {grid: [0.8, 0.9, 1.1, 1.2]}}
  helicopter.Mv: {scale: {grid: [0.8, 0.9, 1.1, 1.2]}}
  helicopter.Ma: {scale: {grid: [0.8, 0.9, 1.1, 1.2]}}
  helicopter.Np: {scale: {grid: [0.8, 0.9, 1.1, 1.2]}}
  helicopter.Nw: {scale: {grid: [0.8, 0.9, 1.1, 1.2]}}
  helicopter.Nr: {scale: {grid: [0.8, 0.9, 1.1, 1.2]}}
  helicopter.Nrfb: {scale: {grid: [0.8, 0.9, 1.1, 1.2]}}
  helicopter.Ncol: {scale: {grid: [0.8, 0.9, 1.1, 1.2]}}
  helicopter.Nped: {scale: {grid: [0.8, 0.9, 1.1, 1.2]}}
  helicopter.Kr: {scale: {grid: [0.8, 0.9, 1.1, 1.2]}}
  helicopter.Krfb: {scale: {grid: [0.8, 0.9, 1.1, 1.2]}}
  helicopter.r_hc_m: {grid: [[0, 0, 0.4], [0, 0, 0.6]]}
pass:
  max_abs_att_err_deg_phi: 0.5
  max_abs_att_err_deg_theta: 0.5
  max_abs_att_err_deg_psi: 0.5
  max_abs_z_err_m: 0.01
  max_abs_x_rel_m: 0.4
  max_abs_y_rel_m: 0.2
