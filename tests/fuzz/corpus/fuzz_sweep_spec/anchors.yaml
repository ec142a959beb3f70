name: &n anchored
description: *n
set: &s
  sim.duration_s: 1
vary:
  helicopter.Xu: &g {grid: [-0.1, -0.2]}
  helicopter.Yv: *g
seed: !!int 3
