# Study: the model-error estimator's forgetting and its translation filter over sea state 3 (issue 13, item 8).
# Asks: as robust-estimator-noise, over a frigate's deck in sea state 3 (the
#   built-in, 300 s, on the robust autopilot it flies), where the estimator as it was
#   (false, 0) mistook the loop's own estimate errors for a 20-50% error of the collective's
#   effectiveness and lost the height (docs/robust.md). Campaign seed 3001, common_seeds.
# Case: sea-state-3 (measured, the tension plan on) as it was when this study was made: the
#   height's gains, the x/y hold, the estimator's memory and the attitude gains the
#   built-in set since 2026-12-17 (robust-sea-hold, robust-sea-memory, robust-attitude) are
#   set back here, so that this study measures the estimator's forgetting and filter alone.
# Size: 2 x 2 estimator arms x 20 seeds = 80 runs.
# Run:  build/tetherland sweep studies/robust-estimator-sea.yaml --db /tmp/robust-estimator-sea.sqlite --jobs 2
#       build/tetherland stats /tmp/robust-estimator-sea.sqlite --by controller.robust.stabilized_forgetting --by controller.robust.translation_filter_hz
# Pass: item 8's bounds: attitude <= 1 deg per axis, |z - z_d| <= 3 cm, excursion_ratio
#   <= 1.25 over t >= 4 s.

name: robust-estimator-sea
base: sea-state-3
set:
  controller.llc.kp_per_s2: [16, 16, 25]
  controller.llc.kd_per_s: [8, 8, 10]
  controller.xy_hold.max_offset_deg: 0
  controller.robust.memory_s: 5
  controller.attitude.kp_per_s2: [9, 9, 9]
  controller.attitude.kd_per_s: [6, 6, 6]
vary:
  controller.robust.stabilized_forgetting: {grid: [false, true]}
  controller.robust.translation_filter_hz: {grid: [0, 3]}
seeds: 20
common_seeds: true
seed: 3001
pass:
  max_abs_att_err_deg_phi: 1.0
  max_abs_att_err_deg_theta: 1.0
  max_abs_att_err_deg_psi: 1.0
  max_abs_z_err_m: 0.03
  excursion_ratio: 1.25
