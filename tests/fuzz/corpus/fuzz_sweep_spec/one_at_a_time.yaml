base: paper-measured
grid_mode: one_at_a_time
vary:
  helicopter.Xu: {grid: [-0.1, -0.2, -0.3]}
  sensing.mode: {grid: [truth, measured]}
  controller.hlc: {choice: [paper, transient_aware]}
