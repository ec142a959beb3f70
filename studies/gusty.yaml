# Study: the paper's autopilot in gusty air (issue 12).
# Asks: whether today's autopilot, on the default sensors over the paper's deck, holds
#   the paper's bounds in 8 m/s of wind from 30 deg off the bow with moderate MIL-F-8785C
#   turbulence and a 5 m/s 1-cos gust from port at 60 s, on 20 seeds (each seed its own
#   turbulence and sensor noise).
# Case: the built-in gusty (120 s): since 2026-12-18 both arms fly its height gains (64, 16)
#   and the robust one its moment and force observers (docs/robust.md, "The air").
# Size: 2 autopilots x 20 seeds = 40 runs.
# Run:  build/tetherland sweep studies/gusty.yaml --db /tmp/gusty.sqlite --jobs 2
#       build/tetherland stats /tmp/gusty.sqlite
# Pass: the paper's bounds as the project states them for measured runs (README,
#   "Headline results"; as latency.yaml), over t >= 4 s against the true deck: attitude
#   error <= 1 deg per axis, |z - z_d| <= 3 cm, |x - x_S| <= 0.4 m, |y - y_S| <= 0.2 m.

name: gusty
base: gusty
vary:
  # the autopilot the built-in flew until 2026-12-17, and the robust one it flies now
  controller.hlc: {grid: [transient_aware, robust]}
seeds: 20
common_seeds: true   # both autopilots on the same seeds
seed: 1
pass:
  max_abs_att_err_deg_phi: 1.0
  max_abs_att_err_deg_theta: 1.0
  max_abs_att_err_deg_psi: 1.0
  max_abs_z_err_m: 0.03
  max_abs_x_rel_m: 0.4
  max_abs_y_rel_m: 0.2
