# Study: sea-state-4 on the robust autopilot (issue 13, item 8).
# Asks: over a frigate's flight deck in sea state 4 (Hs 1.88 m, Tp 8.8 s; 300 s, measured), does the robust formulation hold the attitude within 1 deg, |z - z_d|
#   within 3 cm and excursion_ratio (max(|x|, |y|) over the harmonic-balance reference,
#   summary.json) within 1.25, on >= 95% of the seeds?
# Case: the built-in sea-state-4 with controller.hlc robust, its tension plan off (before) and on.
# Size: the tension plan off and on x 20 seeds = 40 runs.
# Run:  build/tetherland sweep studies/robust-sea-state-4.yaml --db /tmp/robust-sea-state-4.sqlite --jobs 2
# Pass: the issue's item 8 bounds over t >= 4 s.

name: robust-sea-state-4
base: sea-state-4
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
