# Study: the moment and force observers on gusty (issue 13, item 8), where they were chosen.
# Asks: in 8 m/s of wind with moderate turbulence and a 5 m/s gust, which corner of the moment
#   observer (turbulence through Mu, Mv, Lv) and of the force observer (through Zw) holds the
#   attitude within 1 deg, |z - z_d| within 3 cm and excursion_ratio within 1.25 on the most
#   seeds? 0 Hz is off (gusty before 2026-12-18, but for the height's gains set below).
# Case: the built-in gusty (which since carries 8 Hz and 2 Hz, and the height's gains),
#   its observers gridded; the same 50 seeds in every cell, campaign seed 1001 (where the
#   choice is made; report on the other seeds: robust-gusty, gusty, seed 3001).
# Size: 3 x 3 cells x 50 seeds = 450 runs, about 40 s on 2 cores.
# Run:  build/tetherland sweep studies/robust-gusty-observer.yaml --db /tmp/gusty-observer.sqlite --jobs 2
# Pass: the issue's item 8 bounds over t >= 4 s.

name: robust-gusty-observer
base: gusty
set:
  controller.llc.kp_per_s2: [16, 16, 64]
  controller.llc.kd_per_s: [8, 8, 16]
vary:
  controller.robust.moment_observer_hz: {grid: [0, 4, 8]}
  controller.robust.force_observer_hz: {grid: [0, 1, 2]}
seeds: 50
common_seeds: true
seed: 1001
pass:
  max_abs_att_err_deg_phi: 1.0
  max_abs_att_err_deg_theta: 1.0
  max_abs_att_err_deg_psi: 1.0
  max_abs_z_err_m: 0.03
  excursion_ratio: 1.25
