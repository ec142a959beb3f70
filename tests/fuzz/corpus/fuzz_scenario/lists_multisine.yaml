ship:
  kind: multisine
  multisine:
    heave:
      - {amp: 0.2, freq_hz: 0.5, phase_rad: 0}
      - amp: 0.1
        freq_hz: 0.2
    roll: [{amp: 0.05, freq_hz: 0.1}]
