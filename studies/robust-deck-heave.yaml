# Study: the deck's heave on the robust autopilot (issue 13, item 3's "heave to 2 m at
#   0.1 Hz").
# Asks: on a 0.1 Hz deck, does paper-robust hold the attitude (<= 0.5 deg) and the height
#   (<= 1 cm) with the heave from 0.2 to 2 m, the deck level or at 5 deg of roll and pitch,
#   at h_d = 2 m and 1 m? At 5 deg and 0.1 Hz the reference excursion (0.44 m at 2 m, 0.17 m
#   at 1 m) is beyond or near the paper's 0.4/0.2 m, so there excursion_ratio is the measure.
# Case: paper-robust (60 s, truth) over a multisine deck at 0.1 Hz, roll, pitch and heave in
#   phase, the deck estimator's first guess at the deck's frequency (the tension plan
#   predicts the deck through it), the plan off (before) and on (after).
# Size: 5 heaves x 2 attitudes x 2 heights x the plan off and on = 40 runs (one seed).
# Run:  build/tetherland sweep studies/robust-deck-heave.yaml --db /tmp/robust-deck-heave.sqlite --jobs 2
# Pass: the paper's bounds (truth), as elsewhere.

name: robust-deck-heave
base: paper-robust
set:
  ship.kind: multisine
  ship.multisine.roll: [{amp: 0.0872664626, freq_hz: 0.1, phase_rad: 0}]
  ship.multisine.pitch: [{amp: 0.0872664626, freq_hz: 0.1, phase_rad: 0}]
  ship.multisine.heave: [{amp: 0.2, freq_hz: 0.1, phase_rad: 0}]
  estimation.deck.initial_freq_hz: 0.1
vary:
  ship.multisine.heave[0].amp: {grid: [0.2, 0.5, 1.0, 1.5, 2.0]}
  # The deck level, or at 5 deg of roll and pitch (radians).
  ship.multisine.roll[0].amp: {grid: [0.0, 0.0872664626]}
  ship.multisine.pitch[0].amp: {same_as: 'ship.multisine.roll[0].amp'}
  controller.h_d_m: {grid: [2.0, 1.0]}
  controller.robust.tension_plan.enabled: {grid: [false, true]}
seeds: 1
seed: 1
pass:
  max_abs_att_err_deg_phi: 0.5
  max_abs_att_err_deg_theta: 0.5
  max_abs_att_err_deg_psi: 0.5
  max_abs_z_err_m: 0.01
  max_abs_x_rel_m: 0.4
  max_abs_y_rel_m: 0.2
