# The paper's case on everything the design left out: the flapping rotor and stabilizer bar
# through servos, the elastic tether and its winch, the default sensors through the
# navigator, and 20 ms from the sensors' sampling to the actuators, for 120 s, on the robust
# autopilot (issue 13: the robust HLC with the rotor and servos modelled, and its tension
# plan; the transient-aware one until 2026-12-17). Since 2026-12-18 the winch takes up a slack
# rope and the plan keeps 40 N (docs/robust.md, "The truth plant's start").
name: paper-real
description: paper case on the truth plant (flapping, servos, winch), measured, 20 ms latency, robust autopilot, 120 s
seed: 1
plant:
  rotor: flapping
  cable: elastic
  servos:
    enabled: true
  winch:
    slack_takeup_mps: 1.0  # the drive reels a slack rope in at 1 m/s (docs/winch.md section 4; robust-real-takeup)
sim:
  duration_s: 120
  dt_s: 0.02
  plant_integrator: dopri5  # Dormand-Prince 5(4), stepped to the rope's switches (docs/truth-plant.md)
  plant_substeps: 2         # steps of at most 10 ms: the rope's modes up to 231 rad/s (docs/winch.md)
  plant_tolerance: 1e-4     # 10x tighter moves the trajectory by under 1e-4 m (docs/truth-plant.md)
ship:
  kind: paper
controller:
  hlc: robust        # the robust autopilot (issue 13; docs/robust.md)
  dt_llc_s: 0.02
  dt_hlc_s: 0.02
  latency_s: 0.02     # one step from sampling to the actuators
  h_d_m: 2.0
  tension_pref_N: 50
  weight_tension: 0.003
  weight_x_d: 1
  weight_y_d: 1
  attitude:           # the robust autopilot's attitude loop: 5 rad/s, critically damped, not the
    kp_per_s2: [25, 25, 25]   # paper's 3 rad/s (9, 6) (docs/robust.md, "The attitude loop")
    kd_per_s: [10, 10, 10]
  robust:
    tension_plan:     # the tension planned over a deck period (docs/robust.md, "The tension plan")
      enabled: true
      min_tension_N: 40  # margin for the winch's 19 N RMS error on the elastic rope (robust-real-floor-choice)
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
