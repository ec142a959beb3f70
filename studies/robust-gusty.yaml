# Study: gusty on the robust autopilot (issue 13, item 8).
# Asks: over the paper's deck in 8 m/s of wind, moderate turbulence and a 5 m/s 1-cos gust (120 s, measured), does the robust formulation hold the attitude within 1 deg, |z - z_d|
#   within 3 cm and excursion_ratio (max(|x|, |y|) over the harmonic-balance reference,
#   summary.json) within 1.25, on >= 95% of the seeds?
# Case: the built-in gusty with controller.hlc robust, its tension plan off (before) and on
#   (since 2026-12-18 with its moment and force observers: docs/robust.md, "The air").
# Size: the tension plan off and on x 20 seeds = 40 runs.
# Run:  build/tetherland sweep studies/robust-gusty.yaml --db /tmp/robust-gusty.sqlite --jobs 2
# Pass: the issue's item 8 bounds over t >= 4 s.

name: robust-gusty
base: gusty
set:
  controller.hlc: robust
vary:
  controller.robust.tension_plan.enabled: {grid: [false, true]}
seeds: 20
seed: 1
pass:
  max_abs_att_err_deg_phi: 1.0
  max_abs_att_err_deg_theta: 1.0
  max_abs_att_err_deg_psi: 1.0
  max_abs_z_err_m: 0.03
  excursion_ratio: 1.25
