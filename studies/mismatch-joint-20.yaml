# Study: model mismatch, every parameter at once, +-20% (issue 10, part 8).
# Asks: what share of autopilot models whose 27 Table I parameters are each off by a
#   uniform factor in [0.8, 1.2], independently, still fly the paper's case within its
#   bounds? The plant keeps Table I; only controller.model.X moves (scale: the drawn
#   factor multiplies the base value; each factor is a column X@scale).
# Case: paper-long (transient-aware HLC, x/y hold) cut to 60 s; mode truth.
# Parameters: as studies/mismatch-single.yaml (the 27 nonzero entries of Table I; skipped:
#   Yped, Lw, Mw, Mcol, Nv, zero in the paper; the unused rotor-flapping data; g; r_hc_m).
# Size: 2000 runs (seeds: 2000 draws of the 27 factors): a pass rate to within about
#   +-2% (Wilson 95%), and enough runs to bin it by the parameters that matter.
# Run:  build/tetherland sweep studies/mismatch-joint-20.yaml --db /tmp/mismatch-joint-20.sqlite --jobs 2
#       build/tetherland stats /tmp/mismatch-joint-20.sqlite
# Time here: 5.96 s wall with --jobs 2 on a quiet machine (other processes used 5% of a core
#   meanwhile), 11.58 s of CPU (21:45 UTC, this 2-core VM); 21.35 s at load average 5 while
#   others built (21:10 UTC).
# Pass: the paper's bounds as the project states them (README "Headline results",
#   docs/results.md), over t >= 4 s (metrics.settle_s) against the true deck, on the true
#   state: attitude error <= 0.5 deg per axis, |z - z_d| <= 1 cm, and the paper's
#   excursions |x - x_S| <= 0.4 m, |y - y_S| <= 0.2 m. The unperturbed run (x1.0) gives
#   0.187 / 0.221 / 0.085 deg, 1.9 mm, 0.172 m, 0.189 m: it passes, y at 95% of its bound.

name: mismatch-joint-20
base: paper-long
set:
  sim.duration_s: 60
seeds: 2000
seed: 1
vary:
  controller.model.m: {scale: {uniform: [0.8, 1.2]}}
  controller.model.Ixx: {scale: {uniform: [0.8, 1.2]}}
  controller.model.Iyy: {scale: {uniform: [0.8, 1.2]}}
  controller.model.Izz: {scale: {uniform: [0.8, 1.2]}}
  controller.model.Xu: {scale: {uniform: [0.8, 1.2]}}
  controller.model.Xa: {scale: {uniform: [0.8, 1.2]}}
  controller.model.Yv: {scale: {uniform: [0.8, 1.2]}}
  controller.model.Yb: {scale: {uniform: [0.8, 1.2]}}
  controller.model.Za: {scale: {uniform: [0.8, 1.2]}}
  controller.model.Zb: {scale: {uniform: [0.8, 1.2]}}
  controller.model.Zw: {scale: {uniform: [0.8, 1.2]}}
  controller.model.Zr: {scale: {uniform: [0.8, 1.2]}}
  controller.model.Zcol: {scale: {uniform: [0.8, 1.2]}}
  controller.model.Lu: {scale: {uniform: [0.8, 1.2]}}
  controller.model.Lv: {scale: {uniform: [0.8, 1.2]}}
  controller.model.Lb: {scale: {uniform: [0.8, 1.2]}}
  controller.model.Mu: {scale: {uniform: [0.8, 1.2]}}
  controller.model.Mv: {scale: {uniform: [0.8, 1.2]}}
  controller.model.Ma: {scale: {uniform: [0.8, 1.2]}}
  controller.model.Np: {scale: {uniform: [0.8, 1.2]}}
  controller.model.Nw: {scale: {uniform: [0.8, 1.2]}}
  controller.model.Nr: {scale: {uniform: [0.8, 1.2]}}
  controller.model.Nrfb: {scale: {uniform: [0.8, 1.2]}}
  controller.model.Ncol: {scale: {uniform: [0.8, 1.2]}}
  controller.model.Nped: {scale: {uniform: [0.8, 1.2]}}
  controller.model.Kr: {scale: {uniform: [0.8, 1.2]}}
  controller.model.Krfb: {scale: {uniform: [0.8, 1.2]}}
pass:
  max_abs_att_err_deg_phi: 0.5
  max_abs_att_err_deg_theta: 0.5
  max_abs_att_err_deg_psi: 0.5
  max_abs_z_err_m: 0.01
  max_abs_x_rel_m: 0.4
  max_abs_y_rel_m: 0.2
