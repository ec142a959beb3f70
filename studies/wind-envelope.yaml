# Study: how much wind the paper's autopilot takes (issue 12).
# Asks: at which mean wind and turbulence the autopilot, on the default sensors over the
#   paper's deck, stops holding the paper's bounds; its model assumes still air, so a
#   steady wind is a force and a moment it does not know.
# Case: gusty without its gust, 60 s: the mean wind 0 ... 8 m/s from 30 deg off the bow x
#   turbulence none, light, moderate (MIL-F-8785C low altitude at 10 m); 5 seeds a point.
#   Since 2026-12-18 gusty carries the height gains (64, 16) for both arms and the robust
#   arm's moment and force observers (docs/robust.md, "The air").
# Size: 2 autopilots (transient-aware, as until 2026-12-17; robust) x 5 speeds x
#   3 turbulences x 5 seeds = 150 runs.
# Run:  build/tetherland sweep studies/wind-envelope.yaml --db /tmp/wind-envelope.sqlite --jobs 2
#       build/tetherland stats /tmp/wind-envelope.sqlite --by wind.speed_mps --by wind.turbulence
# Pass: the paper's bounds as the project states them for measured runs (README,
#   "Headline results"; as latency.yaml), over t >= 4 s against the true deck: attitude
#   error <= 1 deg per axis, |z - z_d| <= 3 cm, |x - x_S| <= 0.4 m, |y - y_S| <= 0.2 m.

name: wind-envelope
base: gusty
set:
  sim.duration_s: 60
  wind.gusts: []
vary:
  controller.hlc: {grid: [transient_aware, robust]}   # slowest
  wind.speed_mps: {grid: [0, 1, 2, 4, 8]}
  wind.turbulence: {grid: [none, light, moderate]}
seeds: 5
seed: 1
pass:
  max_abs_att_err_deg_phi: 1.0
  max_abs_att_err_deg_theta: 1.0
  max_abs_att_err_deg_psi: 1.0
  max_abs_z_err_m: 0.03
  max_abs_x_rel_m: 0.4
  max_abs_y_rel_m: 0.2
