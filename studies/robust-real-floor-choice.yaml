# Study: the tension plan's floor with the winch's slack take-up, on 100 seeds (issue 13,
#   item 7). The floor paper-real flies is chosen here, on campaign seed 1001; it is
#   reported on studies/paper-real.yaml's shipped seeds (seed 1).
# Asks: at 1 m/s of take-up and a 30 N floor, 2 of robust-real-takeup's 20 seeds there missed
#   item 7's height (3.6 and 3.75 cm), both mid-run, not at the start: the rope went slack under
#   the floor's command, the take-up reeled it in, and the snap taut pulled the helicopter
#   3.5 cm down and tilted it 0.9 deg in roll and pitch. The winch tracks the plan to about
#   19 N RMS on this rope, whatever the floor. Does a floor of 2 or 2.6 times that keep the
#   rope taut, and at what cost in x and y?
# Case: paper-real (the robust autopilot, its tension plan, the elastic tether, sensors,
#   20 ms, 120 s) with the take-up at 1 m/s, the floor gridded; every floor on the same seeds.
# Size: 3 floors x 100 seeds = 300 runs (about 2.5 min on a 2.0 GHz 2-core VM).
# Run:  build/tetherland sweep studies/robust-real-floor-choice.yaml --db /tmp/robust-real-floor-choice.sqlite --jobs 2
# Pass: the issue's item 7 bounds (attitude 1 deg, |z - z_d| 3 cm, |x| 0.4 m, |y| 0.3 m)
#   over t >= 4 s; cable_slack_s and plant_switches_rope are the measures of the rope.

name: robust-real-floor-choice
base: paper-real
set:
  plant.winch.slack_takeup_mps: 1.0
vary:
  controller.robust.tension_plan.min_tension_N: {grid: [30, 40, 50]}
seeds: 100
common_seeds: true
seed: 1001
pass:
  max_abs_att_err_deg_phi: 1.0
  max_abs_att_err_deg_theta: 1.0
  max_abs_att_err_deg_psi: 1.0
  max_abs_z_err_m: 0.03
  max_abs_x_rel_m: 0.4
  max_abs_y_rel_m: 0.3
