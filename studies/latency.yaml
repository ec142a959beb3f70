# Study: sensor latency, every sensor together (issue 10, part 8).
# Asks: how much delay between measurement and release can the measured paper case bear?
#   All eight sensors get the same latency L (same_as), 0 ... 0.1 s. A latency must be a
#   whole multiple of sim.dt_s (0.02 s here; at most 64 steps): the grid is in whole
#   steps. The defaults differ per sensor (effective, rounded to whole steps: GNSS
#   position and velocity 0.08 s, AHRS 0.02 s, gyros 0, winch 0, cable angles at the
#   helicopter 0 and at the deck 0.04 s, heading 0.1 s), so no grid point is the
#   default; studies/latency-per-sensor.yaml moves one sensor at a time from it.
# Case: paper-measured (20 s, default sensors through the navigator).
# Size: 6 latencies x 100 seeds = 600 runs (each latency its own seeds, as in noise.yaml).
# Run:  build/tetherland sweep studies/latency.yaml --db /tmp/latency.sqlite --jobs 2
#       build/tetherland stats /tmp/latency.sqlite --by sensing.ahrs_euler.latency_s
# Time here: 1.27 s wall with --jobs 2 on a quiet machine (other processes used 2% of a core
#   meanwhile), 2.49 s of CPU (21:45 UTC, this 2-core VM); 4.23 s at load average 5 while
#   others built (21:10 UTC).
# Pass: the bounds the project states for measured runs (README "Headline results",
#   docs/results.md), over t >= 4 s against the true deck: attitude error <= 1 deg per
#   axis, |z - z_d| <= 3 cm; and the paper's excursions |x - x_S| <= 0.4 m,
#   |y - y_S| <= 0.2 m, which the project already reports as exceeded on measurements
#   (y 0.16-0.29 m over seeds 1-20): the y bound is kept because it is the paper's, and
#   docs/studies.md gives each bound's own pass count so it does not hide the others.

name: latency
base: paper-measured
vary:
  sensing.ahrs_euler.latency_s: {grid: [0, 0.02, 0.04, 0.06, 0.08, 0.1]}
  sensing.gnss_position.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  sensing.gnss_velocity.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  sensing.body_rates.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  sensing.cable_length.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  sensing.cable_angles_heli.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  sensing.cable_angles_deck.latency_s: {same_as: sensing.ahrs_euler.latency_s}
  sensing.ship_heading.latency_s: {same_as: sensing.ahrs_euler.latency_s}
seeds: 100
seed: 1
pass:
  max_abs_att_err_deg_phi: 1.0
  max_abs_att_err_deg_theta: 1.0
  max_abs_att_err_deg_psi: 1.0
  max_abs_z_err_m: 0.03
  max_abs_x_rel_m: 0.4
  max_abs_y_rel_m: 0.2
