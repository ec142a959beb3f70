# Study: the deck's amplitude on the robust autopilot (issue 13, item 3's amplitudes).
# Asks: at 0.5 Hz, with 0.2 m of heave, does paper-robust hold the paper's bounds with the
#   deck's roll and pitch from 2.5 to 15 deg (the issue asks 10 deg "within the paper's
#   bounds; the reference needs 0.17 m there"), at h_d = 2 m and 1 m, and how far is its
#   excursion from the best constant tension's (excursion_reference_m, excursion_ratio)?
# Case: paper-robust (60 s, truth) over robust-deck-band's multisine deck at 0.5 Hz, pitch
#   at roll's amplitude (same_as), its tension plan off (before) and on (after).
# Size: 6 amplitudes x 2 heights x the plan off and on = 24 runs (mode truth: one seed).
# Run:  build/tetherland sweep studies/robust-deck-amplitude.yaml --db /tmp/robust-deck-amplitude.sqlite --jobs 2
# Pass: the paper's bounds (truth). Where the reference exceeds 0.2 m (12.5 and 15 deg)
#   |y| <= 0.2 m cannot hold for any controller that tracks the deck's attitude exactly,
#   and excursion_ratio is the measure.

name: robust-deck-amplitude
base: paper-robust
set:
  ship.kind: multisine
  ship.multisine.roll: [{amp: 0.0872664626, freq_hz: 0.5, phase_rad: 0}]
  ship.multisine.pitch: [{amp: 0.0872664626, freq_hz: 0.5, phase_rad: 0}]
  ship.multisine.heave: [{amp: 0.2, freq_hz: 0.5, phase_rad: 0}]
vary:
  # 2.5, 5, 7.5, 10, 12.5 and 15 deg, in radians.
  ship.multisine.roll[0].amp: {grid: [0.0436332313, 0.0872664626, 0.1308996939, 0.1745329252, 0.2181661565, 0.2617993878]}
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
