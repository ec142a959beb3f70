base: o.yaml
vary:
  controller.attitude.kp_per_s2: {choice: [[9, 9, 9], [4, 4, 4]]}
  controller.hlc: {grid: ["paper", transient_aware]}
pass: {max_abs_x_rel_m: 1e3}
