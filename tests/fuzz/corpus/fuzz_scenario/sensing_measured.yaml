sensing:
  mode: measured
  noise_scale: 2
  gnss_position:
    rate_hz: 5
    latency_s: 0.1
    sigma_m: [0.01, 0.01, 0.02]
    dropout_prob: 0.1
    dropout_windows_s: [[2, 3], [5, 6]]
  ahrs_euler:
    sigma_deg: 0.1
    quantum_deg: 0.01
    ideal: true
estimation:
  deck:
    num_modes: 2
    initial_freq_hz: [0.3, 0.5]
  heli:
    attitude_tau_s: 0.3
