# The paper's case in gusty air: the paper's deck, the robust autopilot (issue 13: the
# robust HLC and its tension plan; the transient-aware one until 2026-12-17) on the default
# sensors, in a mean wind of 8 m/s from 30 deg off the bow with MIL-F-8785C moderate
# turbulence (the 20 ft wind 30 kt) and a discrete 1-cos gust of 5 m/s from port over 2 s at
# t = 60 s, for 120 s (docs/sea.md, "Wind"). Since 2026-12-18 its autopilot carries the
# moment and force observers and the sea's height gains (docs/robust.md, "The air").
name: gusty
description: paper case, robust autopilot, default sensors in 8 m/s of wind, moderate turbulence and a 5 m/s 1-cos gust, 120 s
seed: 1
sim:
  duration_s: 120
  dt_s: 0.02
ship:
  kind: paper
wind:
  speed_mps: 8
  from_deg: 30
  turbulence: moderate
  height_m: 10            # the deck's height above the sea plus the hover's, rounded
  gusts:
    - {start_s: 60, length_s: 2, amp_mps: [0, 5, 0]}
controller:
  hlc: robust        # the robust autopilot (issue 13; docs/robust.md)
  dt_llc_s: 0.02
  dt_hlc_s: 0.02
  h_d_m: 2.0
  tension_pref_N: 50
  weight_tension: 0.003
  weight_x_d: 1
  weight_y_d: 1
  llc:                # the height at 8 rad/s, critically damped, as the sea's: the vertical
    kp_per_s2: [16, 16, 64]   # turbulence through Zw is 2 m/s^2 RMS (docs/robust.md, "The air")
    kd_per_s: [8, 8, 16]
  attitude:           # the robust autopilot's attitude loop: 5 rad/s, critically damped, not the
    kp_per_s2: [25, 25, 25]   # paper's 3 rad/s (9, 6) (docs/robust.md, "The attitude loop")
    kd_per_s: [10, 10, 10]
  robust:
    moment_observer_hz: 8   # the turbulence's moment through Mu, Mv, Lv, faster than the
    force_observer_hz: 2    # estimator's memory; its heave force through Zw (docs/robust.md, "The air")
    tension_plan:     # the tension planned over a deck period (docs/robust.md, "The tension plan")
      enabled: true
sensing:
  mode: measured       # the sensors' defaults: README, Sensing
estimation:
  deck:
    num_modes: 1
    initial_freq_hz: [0.45]  # 10% below the deck's 0.5 Hz: the filter has to find it
output:
  rate_hz: 50
metrics:
  settle_s: 4
