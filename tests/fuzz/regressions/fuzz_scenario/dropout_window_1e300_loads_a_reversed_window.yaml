sensing:
  gnss_position:
    dropout_windows_s: [[0, 1e300]]
