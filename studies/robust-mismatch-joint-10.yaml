# Study: the robust autopilot against a plant that is off in every parameter at once (issue 13, item 2).
# Asks: with all 27 nonzero Table I parameters of the PLANT (helicopter.X) drawn
#   independently x U[0.9, 1.1] and the autopilot's model at Table I (set below), how many
#   of 200 draws does paper-robust hold within the paper's bounds, and does any diverge?
#   The issue asks >= 95% pass. r_hc is not drawn (a
#   vector key has no uniform draw; robust-mismatch-single varies it alone).
# Case: paper-robust (60 s, the paper's deck, truth mode).
# Size: 200 draws x the tension plan off (before) and on (after) = 400 runs.
# Run:  build/tetherland sweep studies/robust-mismatch-joint-10.yaml --db /tmp/robust-mismatch-joint-10.sqlite --jobs 2
# Pass: the paper's bounds (truth), as robust-mismatch-single.

name: robust-mismatch-joint-10
base: paper-robust
seeds: 200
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
  controller.robust.tension_plan.enabled: {grid: [false, true]}
  helicopter.m: {scale: {uniform: [0.9, 1.1]}}
  helicopter.Ixx: {scale: {uniform: [0.9, 1.1]}}
  helicopter.Iyy: {scale: {uniform: [0.9, 1.1]}}
  helicopter.Izz: {scale: {uniform: [0.9, 1.1]}}
  helicopter.Xu: {scale: {uniform: [0.9, 1.1]}}
  helicopter.Xa: {scale: {uniform: [0.9, 1.1]}}
  helicopter.Yv: {scale: {uniform: [0.9, 1.1]}}
  helicopter.Yb: {scale: {uniform: [0.9, 1.1]}}
  helicopter.Za: {scale: {uniform: [0.9, 1.1]}}
  helicopter.Zb: {scale: {uniform: [0.9, 1.1]}}
  helicopter.Zw: {scale: {uniform: [0.9, 1.1]}}
  helicopter.Zr: {scale: {uniform: [0.9, 1.1]}}
  helicopter.Zcol: {scale: {uniform: [0.9, 1.1]}}
  helicopter.Lu: {scale: {uniform: [0.9, 1.1]}}
  helicopter.Lv: {scale: {uniform: [0.9, 1.1]}}
  helicopter.Lb: {scale: {uniform: [0.9, 1.1]}}
  helicopter.Mu: {scale: {uniform: [0.9, 1.1]}}
  helicopter.Mv: {scale: {uniform: [0.9, 1.1]}}
  helicopter.Ma: {scale: {uniform: [0.9, 1.1]}}
  helicopter.Np: {scale: {uniform: [0.9, 1.1]}}
  helicopter.Nw: {scale: {uniform: [0.9, 1.1]}}
  helicopter.Nr: {scale: {uniform: [0.9, 1.1]}}
  helicopter.Nrfb: {scale: {uniform: [0.9, 1.1]}}
  helicopter.Ncol: {scale: {uniform: [0.9, 1.1]}}
  helicopter.Nped: {scale: {uniform: [0.9, 1.1]}}
  helicopter.Kr: {scale: {uniform: [0.9, 1.1]}}
  helicopter.Krfb: {scale: {uniform: [0.9, 1.1]}}
pass:
  max_abs_att_err_deg_phi: 0.5
  max_abs_att_err_deg_theta: 0.5
  max_abs_att_err_deg_psi: 0.5
  max_abs_z_err_m: 0.01
  max_abs_x_rel_m: 0.4
  max_abs_y_rel_m: 0.2
