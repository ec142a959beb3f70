sensing:
  gnss_position:
    rate_hz: 1e-300
