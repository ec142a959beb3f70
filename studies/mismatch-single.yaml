# Study: model mismatch, one parameter at a time (issue 10, part 8).
# Asks: how far can one Table I parameter of the AUTOPILOT'S model (controller.model.X)
#   be off before the paper's case leaves its bounds? The plant keeps Table I; each
#   parameter is scaled by 0.70 ... 1.30 (step 0.05) on its own, the others at their base
#   (grid_mode: one_at_a_time adds the columns grid_key, grid_value).
# Case: paper-long (transient-aware HLC, x/y hold) cut to 60 s; mode truth.
# Parameters: the 27 nonzero entries of Table I (docs/model.md section 3): m Ixx Iyy Izz
#   Xu Xa Yv Yb Za Zb Zw Zr Zcol Lu Lv Lb Mu Mv Ma Np Nw Nr Nrfb Ncol Nped Kr Krfb.
#   Skipped: Yped, Lw, Mw, Mcol, Nv (zero in the paper: scaling 0 does nothing); the
#   rotor-flapping and stabiliser-bar data Ab ... Dlat, tau_f, tau_s (used by no
#   equation: docs/model.md section 19); g (not in the table); r_hc_m (a project
#   decision [D 3], not Table I). Kr and Krfb are kept although the autopilot never uses
#   them (the yaw damper is the plant's alone): the study shows it.
# Size: 27 parameters x 13 factors = 351 runs, 1 seed each (mode truth: nothing is drawn;
#   the x1.0 point is the same run 27 times, once per parameter).
# Run:  build/tetherland sweep studies/mismatch-single.yaml --db /tmp/mismatch-single.sqlite --jobs 2
#       build/tetherland stats /tmp/mismatch-single.sqlite --by grid_key --by grid_value --bins 13
# Time here: 1.19 s wall with --jobs 2 on a quiet machine (other processes used 3% of a core
#   meanwhile), 2.25 s of CPU (21:45 UTC, this 2-core VM); 3.92 s at load average 5 while
#   others built (21:10 UTC).
# Pass: the paper's bounds as the project states them (README "Headline results",
#   docs/results.md), over t >= 4 s (metrics.settle_s) against the true deck, on the true
#   state: attitude error <= 0.5 deg per axis, |z - z_d| <= 1 cm, and the paper's
#   excursions |x - x_S| <= 0.4 m, |y - y_S| <= 0.2 m. The unperturbed run (x1.0) gives
#   0.187 / 0.221 / 0.085 deg, 1.9 mm, 0.172 m, 0.189 m: it passes, y at 95% of its bound.

name: mismatch-single
base: paper-long
set:
  sim.duration_s: 60
grid_mode: one_at_a_time
seeds: 1
seed: 1
vary:
  controller.model.m: {scale: {grid: [0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.15, 1.2, 1.25, 1.3]}}
  controller.model.Ixx: {scale: {grid: [0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.15, 1.2, 1.25, 1.3]}}
  controller.model.Iyy: {scale: {grid: [0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.15, 1.2, 1.25, 1.3]}}
  controller.model.Izz: {scale: {grid: [0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.15, 1.2, 1.25, 1.3]}}
  controller.model.Xu: {scale: {grid: [0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.15, 1.2, 1.25, 1.3]}}
  controller.model.Xa: {scale: {grid: [0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.15, 1.2, 1.25, 1.3]}}
  controller.model.Yv: {scale: {grid: [0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.15, 1.2, 1.25, 1.3]}}
  controller.model.Yb: {scale: {grid: [0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.15, 1.2, 1.25, 1.3]}}
  controller.model.Za: {scale: {grid: [0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.15, 1.2, 1.25, 1.3]}}
  controller.model.Zb: {scale: {grid: [0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.15, 1.2, 1.25, 1.3]}}
  controller.model.Zw: {scale: {grid: [0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.15, 1.2, 1.25, 1.3]}}
  controller.model.Zr: {scale: {grid: [0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.15, 1.2, 1.25, 1.3]}}
  controller.model.Zcol: {scale: {grid: [0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.15, 1.2, 1.25, 1.3]}}
  controller.model.Lu: {scale: {grid: [0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.15, 1.2, 1.25, 1.3]}}
  controller.model.Lv: {scale: {grid: [0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.15, 1.2, 1.25, 1.3]}}
  controller.model.Lb: {scale: {grid: [0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.15, 1.2, 1.25, 1.3]}}
  controller.model.Mu: {scale: {grid: [0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.15, 1.2, 1.25, 1.3]}}
  controller.model.Mv: {scale: {grid: [0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.15, 1.2, 1.25, 1.3]}}
  controller.model.Ma: {scale: {grid: [0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.15, 1.2, 1.25, 1.3]}}
  controller.model.Np: {scale: {grid: [0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.15, 1.2, 1.25, 1.3]}}
  controller.model.Nw: {scale: {grid: [0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.15, 1.2, 1.25, 1.3]}}
  controller.model.Nr: {scale: {grid: [0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.15, 1.2, 1.25, 1.3]}}
  controller.model.Nrfb: {scale: {grid: [0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.15, 1.2, 1.25, 1.3]}}
  controller.model.Ncol: {scale: {grid: [0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.15, 1.2, 1.25, 1.3]}}
  controller.model.Nped: {scale: {grid: [0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.15, 1.2, 1.25, 1.3]}}
  controller.model.Kr: {scale: {grid: [0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.15, 1.2, 1.25, 1.3]}}
  controller.model.Krfb: {scale: {grid: [0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.15, 1.2, 1.25, 1.3]}}
pass:
  max_abs_att_err_deg_phi: 0.5
  max_abs_att_err_deg_theta: 0.5
  max_abs_att_err_deg_psi: 0.5
  max_abs_z_err_m: 0.01
  max_abs_x_rel_m: 0.4
  max_abs_y_rel_m: 0.2
