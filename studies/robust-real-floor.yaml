# Study: the tension plan's floor on the truth plant's elastic tether (issue 13, item 7).
# Asks: on paper-real's elastic tether and winch with the robust formulation and its tension
#   plan, how much of the slack rope comes from the plan's 10 N floor, and does a higher
#   floor (controller.robust.tension_plan.min_tension_N) keep the item-7 bounds, in truth
#   (a perfect navigator) and on the sensors? The winch's tension loop turns relative
#   motion into tension error (docs/winch.md section 3), and a command near 10 N leaves
#   no margin for it.
# Case: paper-real with controller.hlc robust, controller.robust.rotor_dynamics true, the
#   tension plan on, plant.cable elastic (paper-real's own).
# Size: 2 sensing modes x 3 floors x 20 seeds = 120 runs.
# Run:  build/tetherland sweep studies/robust-real-floor.yaml --db /tmp/robust-real-floor.sqlite --jobs 2
# Pass: the issue's item 7 bounds (attitude 1 deg, |z - z_d| 3 cm, |x| 0.4 m, |y| 0.3 m)
#   over t >= 4 s; cable_slack_s and cable_tension_tracking_rms_N are the measures.

name: robust-real-floor
base: paper-real
set:
  plant.winch.slack_takeup_mps: 0   # the winch as it was (paper-real takes up a slack rope since 2026-12-18)
  controller.hlc: robust
  controller.robust.rotor_dynamics: true
  controller.robust.tension_plan.enabled: true
vary:
  sensing.mode: {grid: [truth, measured]}
  controller.robust.tension_plan.min_tension_N: {grid: [10, 30, 60]}
seeds: 20
seed: 1
pass:
  max_abs_att_err_deg_phi: 1.0
  max_abs_att_err_deg_theta: 1.0
  max_abs_att_err_deg_psi: 1.0
  max_abs_z_err_m: 0.03
  max_abs_x_rel_m: 0.4
  max_abs_y_rel_m: 0.3
