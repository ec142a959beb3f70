# Study: the deck band on the robust autopilot (issue 13, item 3).
# Asks: with 5 deg of roll and pitch and 0.2 m of heave at one frequency from 0.07 to
#   1.5 Hz, at h_d = 2 m and 1 m, does paper-robust hold the attitude (<= 0.5 deg) and the
#   height (<= 1 cm), and how far is its excursion from what exact attitude tracking
#   costs at the best constant tension (summary excursion_reference_m, excursion_ratio;
#   docs/model.md)? The issue asks excursion_ratio <= 1.25 everywhere.
# Case: paper-robust (60 s, truth) over a multisine deck (deck-envelope's, at 5 deg), its
#   tension plan off (the per-tick solve's tension: before) and on (after).
# Size: 12 frequencies x 2 heights x the tension plan off and on = 48 runs.
# Run:  build/tetherland sweep studies/robust-deck-band.yaml --db /tmp/robust-deck-band.sqlite --jobs 2
# Pass: the paper's bounds (truth), as elsewhere; where the reference exceeds 0.4/0.2 m
#   the excursion bound cannot hold for any controller, and excursion_ratio is the measure.

name: robust-deck-band
base: paper-robust
set:
  ship.kind: multisine
  ship.multisine.roll: [{amp: 0.0872664626, freq_hz: 0.5, phase_rad: 0}]
  ship.multisine.pitch: [{amp: 0.0872664626, freq_hz: 0.5, phase_rad: 0}]
  ship.multisine.heave: [{amp: 0.2, freq_hz: 0.5, phase_rad: 0}]
vary:
  ship.multisine.roll[0].freq_hz: {grid: [0.07, 0.1, 0.15, 0.2, 0.225, 0.25, 0.3, 0.4, 0.5, 0.75, 1.0, 1.5]}
  ship.multisine.pitch[0].freq_hz: {same_as: 'ship.multisine.roll[0].freq_hz'}
  ship.multisine.heave[0].freq_hz: {same_as: 'ship.multisine.roll[0].freq_hz'}
  controller.h_d_m: {grid: [2.0, 1.0]}
  # The tension plan predicts the deck through a deck estimator (truth mode: its own, fed
  # the true deck), whose first frequency guess must lie within a factor 2 of the deck's.
  estimation.deck.initial_freq_hz: {same_as: 'ship.multisine.roll[0].freq_hz'}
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
