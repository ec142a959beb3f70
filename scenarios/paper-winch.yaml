# The paper's case on the elastic tether: a 4 mm Dyneema rope paid out by the deck winch,
# which follows the commanded tension with its own loop (docs/winch.md). The rope's
# modes (up to 231 rad/s) and its snaps need the plant in steps of at most 10 ms, adapted
# to the rope's transients.
name: paper-winch
description: paper case on the elastic cable and the deck winch
plant:
  cable: elastic
sim:
  duration_s: 20
  dt_s: 0.02
  plant_integrator: dopri5  # Dormand-Prince 5(4), stepped to the rope's switches (docs/truth-plant.md)
  plant_substeps: 2         # steps of at most 10 ms: the rope's modes up to 231 rad/s (docs/winch.md)
  plant_tolerance: 1e-4     # 10x tighter moves the trajectory by under 1e-4 m (docs/truth-plant.md)
ship:
  kind: paper          # heave 0.2 sin(pi t) m, roll and pitch 5 deg sin(pi t)
controller:
  hlc: transient_aware
  dt_llc_s: 0.02     # the paper's dT_L; the transient-aware HLC runs at the LLC rate
  dt_hlc_s: 0.02
  h_d_m: 2.0           # CoM 2 m above the anchor: cable 1.5 m with r_hc_m = [0, 0, 0.5]
  tension_pref_N: 50    # preferred point of E21's redundant solution set...
  weight_tension: 0.003 # ...held loosely, so the tension is free to hold x, y over the deck
  weight_x_d: 1
  weight_y_d: 1
  attitude:             # E20 gains: omega_n = 3 rad/s, critically damped
    kp_per_s2: [9, 9, 9]
    kd_per_s: [6, 6, 6]
output:
  rate_hz: 50
metrics:
  settle_s: 4
