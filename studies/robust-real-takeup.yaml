# Study: the deck winch's slack take-up on the truth plant (issue 13, item 7).
# Asks: paper-real on sensors failed item 7 on every seed, and only over its first 20 s
#   (from t = 20 s on, 12 of 20 seeds held every bound). Is that startup transient the
#   winch's? Its first tick meets the deck moving away at 0.52 m/s with the drum at rest:
#   the rope spikes, the tension loop's integrator winds toward payout, and the drum then
#   pays out for about 1.2 s into a slack rope while the integrator unwinds at the command's
#   10-50 N/s. The navigator refuses a slack tether's samples, so the deck filter coasts on
#   4 samples and its roll and pitch reach 4-6 deg off. With plant.winch.slack_takeup_mps
#   the drive reels a slack rope in at that speed (docs/winch.md section 4); with the tension
#   plan's floor at 30 N (robust-real-floor) the rope has margin for the winch's error.
# Case: paper-real (the robust autopilot, its rotor and servos modelled, the tension plan
#   on, the elastic tether), the take-up and the floor gridded, on sensors and in truth.
# Size: 2 sensing modes x 4 take-up speeds x 2 floors x 20 seeds = 320 runs (about 80 s on a 2.0 GHz 2-core VM).
# Run:  build/tetherland sweep studies/robust-real-takeup.yaml --db /tmp/robust-real-takeup.sqlite --jobs 2
# Pass: the issue's item 7 bounds (attitude 1 deg, |z - z_d| 3 cm, |x| 0.4 m, |y| 0.3 m)
#   over t >= 4 s; cable_slack_s is the measure of the rope.

name: robust-real-takeup
base: paper-real
vary:
  sensing.mode: {grid: [measured, truth]}
  plant.winch.slack_takeup_mps: {grid: [0, 0.5, 1, 2]}
  controller.robust.tension_plan.min_tension_N: {grid: [10, 30]}
seeds: 20
seed: 1
pass:
  max_abs_att_err_deg_phi: 1.0
  max_abs_att_err_deg_theta: 1.0
  max_abs_att_err_deg_psi: 1.0
  max_abs_z_err_m: 0.03
  max_abs_x_rel_m: 0.4
  max_abs_y_rel_m: 0.3
