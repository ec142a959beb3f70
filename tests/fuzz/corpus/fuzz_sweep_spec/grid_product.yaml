# Every top key: a two-by-two grid, replicated, with a pass bound.
name: grid-product
description: h_d and the HLC period on the paper case
base: paper
set:
  sim.duration_s: 2
  controller.weight_tension: 0.003
vary:
  controller.h_d_m: {grid: [2.0, 2.5]}
  controller.dt_hlc_s: {grid: [0.02, 0.04]}
seeds: 2
seed: 11
pass:
  max_abs_x_rel_m: 0.3
grid_mode: product
