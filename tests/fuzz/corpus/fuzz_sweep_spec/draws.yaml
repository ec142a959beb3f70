seed: 7
seeds: 50
vary:
  helicopter.Xu: {uniform: [-0.1, -0.01]}
  helicopter.Yv: {normal: [-0.3, 0.05]}
  helicopter.m: {log_uniform: [5, 20]}
  controller.model.Xu: {same_as: helicopter.Xu}
