# Study: what the deck band's excursion_ratio is made of (issue 13, item 3).
# Asks: robust-deck-band's plan-on arm finds excursion_ratio <= 1.25 at 2 of 24 points.
#   How much of the excess is the heave (the reference is linear in the deck's motion, and
#   heave moves x and y only through second-order terms: the thrust that follows the heave
#   acts along a rotor axis tilted with the deck), and how much is the start (the metrics
#   over t >= 4 s of 60 s hold the engagement's transient of the lightly damped slow x/y
#   mode)? The heave at 0.2 m (the deck band's) or none, the metrics over t >= 4 s (the
#   deck band's) or over the last 10 s (metrics.settle_s 50: nearly the periodic response).
# Case: robust-deck-band's, plan on (paper-robust as built). metrics.settle_s changes only
#   what the summary measures, not the flight: both settle arms are the same runs.
# Size: 12 frequencies x 2 heights x 2 heaves x 2 windows = 96 runs (one seed).
# Run:  build/tetherland sweep studies/robust-deck-band-parts.yaml --db /tmp/robust-deck-band-parts.sqlite --jobs 2
# Pass: the paper's bounds (truth), as in robust-deck-band; excursion_ratio is the measure.

name: robust-deck-band-parts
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
  estimation.deck.initial_freq_hz: {same_as: 'ship.multisine.roll[0].freq_hz'}
  controller.h_d_m: {grid: [2.0, 1.0]}
  ship.multisine.heave[0].amp: {grid: [0.2, 0.0]}
  metrics.settle_s: {grid: [4, 50]}
seeds: 1
seed: 1
pass:
  max_abs_att_err_deg_phi: 0.5
  max_abs_att_err_deg_theta: 0.5
  max_abs_att_err_deg_psi: 0.5
  max_abs_z_err_m: 0.01
  max_abs_x_rel_m: 0.4
  max_abs_y_rel_m: 0.2
