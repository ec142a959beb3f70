sensing:
  ahrs_euler:
    latency_s: 1e300
