output:
  rate_hz: 1e-300
