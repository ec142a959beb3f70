vary:
  helicopter.Xu: {grid: [-0.1]}
pass:
  max_abs_x_rel: 0.3
  max_abs_x_rel_m: big
