vary:
  helicopter.Xu: {poisson: 3}
  helicopter.Yv: {uniform: [2, 1]}
  helicopter.m: {log_uniform: [-1, 1]}
  helicopter.Zw: {normal: [1, -1]}
  controller.hlc: {scale: {grid: [1]}}
  controller.model.Xu: {same_as: helicopter.Xu}
