# The robust autopilot (issue 13: the robust HLC and its tension plan, the x/y hold, default
# sensors through the navigator; the paper's transient-aware one until 2026-12-17) over a
# frigate's flight deck in sea state 3: Bales' North Atlantic Hs 0.88 m, Tp 7.5 s, JONSWAP,
# waves 45 deg off the bow (ship.sea.direction_deg 135) at 5 m/s, the anchor 45 m aft of and
# 4 m above the ship's centre of gravity, the air over the deck still (docs/sea.md).
name: sea-state-3
description: robust autopilot, measured, over a frigate's deck in sea state 3 (Hs 0.88 m, Tp 7.5 s), 300 s
seed: 1
sim:
  duration_s: 300
  dt_s: 0.02
ship:
  kind: spectral
  sea_state: 3
  anchor_offset_m: [-45, 0, -4]   # the flight deck: aft, above G
wind:                  # a true wind from astern at the ship's speed: still air over the deck
  speed_mps: 5         # (the sea alone; the air's own effect is the built-in gusty's)
  from_deg: 180
controller:
  hlc: robust        # the robust autopilot (issue 13; docs/robust.md)
  dt_llc_s: 0.02
  dt_hlc_s: 0.02
  h_d_m: 2.0
  tension_pref_N: 50
  weight_tension: 0.003
  weight_x_d: 1
  weight_y_d: 1
  llc:                # the height at 8 rad/s, critically damped: the heave's acceleration estimate
    kp_per_s2: [16, 16, 64]   # errs by 0.2 m/s^2 RMS, 3 cm at 25 s^-2 (docs/robust.md, "The sea")
    kd_per_s: [8, 8, 16]
  attitude:           # the robust autopilot's attitude loop: 5 rad/s, critically damped, not the
    kp_per_s2: [25, 25, 25]   # paper's 3 rad/s (9, 6) (docs/robust.md, "The attitude loop")
    kd_per_s: [10, 10, 10]
  xy_hold:            # the deck is nearly level at the anchor, so the tension cannot steer x, y:
    max_offset_deg: 0.5   # up to 0.5 deg of attitude damps their slow mode (item 8 allows 1 deg)
  robust:
    memory_s: 20      # the model-error estimator's memory over 3 deck periods, not 5 s (docs/robust.md, "The sea")
    tension_plan:     # the tension planned over a deck period (docs/robust.md, "The tension plan")
      enabled: true
sensing:
  mode: measured       # the sensors' defaults: README, Sensing
estimation:
  deck:
    num_modes: 1
    initial_freq_hz: [0.16]  # 10% below the deck's encounter peak, 0.174 Hz: the filter has to find it
output:
  rate_hz: 50
metrics:
  settle_s: 4
