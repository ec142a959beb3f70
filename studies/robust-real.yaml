# Study: the truth plant on the robust autopilot with its rotor and servos modelled (issue 13, item 7).
# Asks: on paper-real (the flapping rotor and stabilizer bar through servos, the elastic
#   tether and its winch, 20 ms of loop latency, 120 s), does the robust formulation with
#   controller.robust.rotor_dynamics hold the attitude within 1 deg, |z - z_d| within 3 cm,
#   |x| within 0.4 m and |y| within 0.3 m on every seed? The sensors (measured) and the
#   truth (a perfect navigator), the elastic tether and the ideal cable, apart, to tell
#   which part of the truth plant decides.
# Case: paper-real with controller.hlc robust and controller.robust.rotor_dynamics true.
# Size: 2 sensing modes x 2 cables x the tension plan off and on x 20 seeds = 160 runs.
# Run:  build/tetherland sweep studies/robust-real.yaml --db /tmp/robust-real.sqlite --jobs 2
# Pass: the issue's item 7 bounds (attitude 1 deg, |z - z_d| 3 cm, |x| 0.4 m, |y| 0.3 m) over t >= 4 s.

name: robust-real
base: paper-real
set:
  plant.winch.slack_takeup_mps: 0   # paper-real as it was before 2026-12-18: no take-up, the 10 N floor
  controller.robust.tension_plan.min_tension_N: 10
  controller.hlc: robust
  controller.robust.rotor_dynamics: true
vary:
  sensing.mode: {grid: [measured, truth]}
  plant.cable: {grid: [elastic, ideal]}
  controller.robust.tension_plan.enabled: {grid: [false, true]}
seeds: 20
seed: 1
pass:
  max_abs_att_err_deg_phi: 1.0
  max_abs_att_err_deg_theta: 1.0
  max_abs_att_err_deg_psi: 1.0
  max_abs_z_err_m: 0.03
  max_abs_x_rel_m: 0.4
  max_abs_y_rel_m: 0.3
