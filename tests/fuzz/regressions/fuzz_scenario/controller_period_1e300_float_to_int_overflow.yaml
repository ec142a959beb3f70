controller:
  dt_llc_s: 1e300
