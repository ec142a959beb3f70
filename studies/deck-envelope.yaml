# Study: the deck-motion envelope (issue 10, part 8).
# Asks: over which deck motions does the autopilot, tuned on the paper's 5 deg, 0.5 Hz
#   deck, hold the bounds? Roll and pitch amplitude 0.5 ... 15 deg (written in radians:
#   the multisine amplitudes are radians) x deck frequency 0.05 ... 1.5 Hz.
# Deck: a multisine set in `set`, one component per axis, all in phase as the paper's
#   deck (heave, roll and pitch ~ sin(2 pi f t)); pitch takes roll's amplitude (same_as),
#   pitch and heave take roll's frequency (same_as). Heave is the paper's 0.2 m at every
#   frequency (a choice: its acceleration grows as f^2, 2.0 m/s^2 at 0.5 Hz, 17.8 m/s^2
#   at 1.5 Hz). No surge, sway or yaw.
# Case: paper-long (transient-aware HLC, x/y hold), its 120 s: 6 deck periods at 0.05 Hz
#   (the metrics over t >= 4 s); mode truth.
# Note: a same_as target that names a list item is quoted in a flow mapping
#   ({same_as: 'ship.multisine.roll[0].amp'}): '[' and ']' end a plain flow scalar.
# Size: 7 amplitudes x 15 frequencies = 105 runs, 1 seed each (mode truth: nothing is drawn).
# Run:  build/tetherland sweep studies/deck-envelope.yaml --db /tmp/deck-envelope.sqlite --jobs 2
#       build/tetherland stats /tmp/deck-envelope.sqlite --by 'ship.multisine.roll[0].freq_hz' --by 'ship.multisine.roll[0].amp' --bins 15
# Time here: 0.56 s wall with --jobs 2 on a quiet machine (other processes used 4% of a core
#   meanwhile), 1.08 s of CPU (21:45 UTC, this 2-core VM); 2.35 s at load average 5 while
#   others built (21:10 UTC).
# Pass: the paper's bounds as the project states them (README "Headline results",
#   docs/results.md), over t >= 4 s (metrics.settle_s) against the true deck, on the true
#   state: attitude error <= 0.5 deg per axis, |z - z_d| <= 1 cm, and the paper's
#   excursions |x - x_S| <= 0.4 m, |y - y_S| <= 0.2 m. The paper's deck (5 deg, 0.5 Hz) gives
#   0.187 / 0.221 deg, 1.9 mm, 0.172 m, 0.189 m: it passes, y at 95% of its bound.

name: deck-envelope
base: paper-long
set:
  ship.kind: multisine
  ship.multisine.roll: [{amp: 0.0872664626, freq_hz: 0.5, phase_rad: 0}]
  ship.multisine.pitch: [{amp: 0.0872664626, freq_hz: 0.5, phase_rad: 0}]
  ship.multisine.heave: [{amp: 0.2, freq_hz: 0.5, phase_rad: 0}]
vary:
  ship.multisine.roll[0].amp: {grid: [0.0087266463, 0.0174532925, 0.0436332313, 0.0872664626, 0.1308996939, 0.1745329252, 0.2617993878]}
  ship.multisine.pitch[0].amp: {same_as: 'ship.multisine.roll[0].amp'}
  ship.multisine.roll[0].freq_hz: {grid: [0.05, 0.1, 0.15, 0.2, 0.225, 0.25, 0.275, 0.3, 0.4, 0.5, 0.6, 0.75, 1.0, 1.25, 1.5]}
  ship.multisine.pitch[0].freq_hz: {same_as: 'ship.multisine.roll[0].freq_hz'}
  ship.multisine.heave[0].freq_hz: {same_as: 'ship.multisine.roll[0].freq_hz'}
seeds: 1
seed: 1
pass:
  max_abs_att_err_deg_phi: 0.5
  max_abs_att_err_deg_theta: 0.5
  max_abs_att_err_deg_psi: 0.5
  max_abs_z_err_m: 0.01
  max_abs_x_rel_m: 0.4
  max_abs_y_rel_m: 0.2
