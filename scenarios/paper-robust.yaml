# The paper's case on the robust autopilot (issue 13): paper-long's transient-aware HLC and
# x/y hold, over a model corrected in flight by the model-error estimator (controller.hlc
# robust, controller.robust; docs/robust.md) and its tension planned over a deck period
# (controller.robust.tension_plan; docs/robust.md, "The tension plan") from the deck
# estimator's first half second ("The plan's start"), its attitude loop at
# 5 rad/s rather than the paper's 3 (docs/robust.md, "The attitude loop"), with the moment
# observer at 4 Hz since 2026-12-18, for 60 s.
name: paper-robust
description: paper case on the robust autopilot (model corrected in flight), 60 s
sim:
  duration_s: 60
  dt_s: 0.02
ship:
  kind: paper
controller:
  hlc: robust
  dt_llc_s: 0.02
  dt_hlc_s: 0.02
  h_d_m: 2.0
  tension_pref_N: 50
  weight_tension: 0.003
  weight_x_d: 1
  weight_y_d: 1
  attitude:           # the robust autopilot's attitude loop: 5 rad/s, critically damped, not the
    kp_per_s2: [25, 25, 25]   # paper's 3 rad/s (9, 6) (docs/robust.md, "The attitude loop")
    kd_per_s: [10, 10, 10]
  xy_hold:
    max_offset_deg: 0.2
    kp_per_s2: 0.25
    kd_per_s: 1.0
    capture:            # engaged off the anchor or the deck's attitude: up to 8 deg, docs/robust.md
      max_offset_deg: 8
      near_m: 0.3
      ramp_m: 1.0
      settle_s: 2
      attitude_deg: 5
  robust:
    moment_observer_hz: 4   # the moment the corrected model leaves, low-passed: docs/robust.md,
                            # "The moment observer on the paper's deck"
    tension_plan:
      enabled: true
      start_when_warm: true   # from 0.5 s, not 2.1 s: docs/robust.md, "The plan's start"
output:
  rate_hz: 50
metrics:
  settle_s: 4
