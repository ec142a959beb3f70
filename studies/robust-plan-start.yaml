# Study: when the tension plan starts (issue 13, item 3; controller.robust.tension_plan.
#   start_when_warm, paper-robust's since 2026-12-18).
# Asks: robust-deck-band-parts found most of the deck band's excursion_ratio over t >= 4 s
#   in the start. Until 2026-12-18 the plan waited for the deck estimator to be healthy:
#   one period of the slowest frequency guess after its first sample (2 s at 0.5 Hz, 14 s
#   at 0.07 Hz), while the per-tick solve's tension let x and y swing. Planning once the
#   estimator is warm (warmup_samples, 0.5 s) instead: what does it do over the deck band?
# Case: robust-deck-band's (paper-robust, 60 s, truth, 5 deg and 0.2 m at one frequency,
#   the deck estimator's guess at the deck's frequency), plan on, start_when_warm false
#   (before) and true (after).
# Size: 12 frequencies x 2 heights x 2 = 48 runs (one seed).
# Run:  build/tetherland sweep studies/robust-plan-start.yaml --db /tmp/robust-plan-start.sqlite --jobs 2
# Pass: the paper's bounds (truth); excursion_ratio is the measure.

name: robust-plan-start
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
  controller.robust.tension_plan.start_when_warm: {grid: [false, true]}
seeds: 1
seed: 1
pass:
  max_abs_att_err_deg_phi: 0.5
  max_abs_att_err_deg_theta: 0.5
  max_abs_att_err_deg_psi: 0.5
  max_abs_z_err_m: 0.01
  max_abs_x_rel_m: 0.4
  max_abs_y_rel_m: 0.2
