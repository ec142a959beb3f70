controller:
  limits:
    dcol_min: "-2\r\n  x"
