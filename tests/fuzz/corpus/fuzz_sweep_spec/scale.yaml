base: s.yaml
set:
  ship.multisine.heave[0].freq_hz: 0.4
vary:
  ship.multisine.roll[1].amp: {scale: {grid: [0.5, 1, 2]}}
  controller.attitude.kp_per_s2: {scale: {uniform: [0.8, 1.2]}}
  controller.attitude.kd_per_s: {same_as: controller.attitude.kp_per_s2}
  helicopter.m: {scale: {normal: [1, 0.05]}}
  helicopter.Xu: {scale: {log_uniform: [0.5, 2]}}
  controller.dt_llc_s: {scale: {choice: [1, 2]}}
