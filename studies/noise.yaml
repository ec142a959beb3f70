# Study: sensor noise (issue 10, part 8).
# Asks: how much more sensor noise than the defaults does the measured paper case bear?
#   sensing.noise_scale multiplies every sensor's sigma, bias and bias walk (not its
#   quantization), and the navigator's assumed noise follows it.
# Case: paper-measured (20 s, default sensors through the navigator, deck filter started
#   at 0.45 Hz against the deck's 0.5 Hz).
# Size: 7 scales (0.5 ... 4) x 100 seeds = 700 runs. Each run's scenario seed is drawn
#   from (campaign seed, run index), so each scale gets its own 100 seeds (the scales are
#   not compared on the same noise draws).
# Run:  build/tetherland sweep studies/noise.yaml --db /tmp/noise.sqlite --jobs 2
#       build/tetherland stats /tmp/noise.sqlite --by sensing.noise_scale
# Time here: 2.54 s wall with --jobs 2 on a quiet machine (other processes used 24% of a core
#   meanwhile), 4.43 s of CPU (21:45 UTC, this 2-core VM); 8.26 s at load average 5 while
#   others built (21:10 UTC).
# Pass: the bounds the project states for measured runs (README "Headline results",
#   docs/results.md), over t >= 4 s against the true deck: attitude error <= 1 deg per
#   axis, |z - z_d| <= 3 cm; and the paper's excursions |x - x_S| <= 0.4 m,
#   |y - y_S| <= 0.2 m, which the project already reports as exceeded on measurements
#   (y 0.16-0.29 m over seeds 1-20): the y bound is kept because it is the paper's, and
#   docs/studies.md gives each bound's own pass count so it does not hide the others.

name: noise
base: paper-measured
vary:
  sensing.noise_scale: {grid: [0.5, 1, 1.5, 2, 2.5, 3, 4]}
seeds: 100
seed: 1
pass:
  max_abs_att_err_deg_phi: 1.0
  max_abs_att_err_deg_theta: 1.0
  max_abs_att_err_deg_psi: 1.0
  max_abs_z_err_m: 0.03
  max_abs_x_rel_m: 0.4
  max_abs_y_rel_m: 0.2
