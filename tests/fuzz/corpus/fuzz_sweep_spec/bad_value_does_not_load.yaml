vary:
  helicopter.m: {uniform: [-1, 1]}
  controller.attitude.kp_per_s2: {choice: [16]}
