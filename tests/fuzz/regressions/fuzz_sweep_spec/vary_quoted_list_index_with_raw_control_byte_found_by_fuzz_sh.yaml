base: s.yaml
set:
  "ship.multisine.heave[0].amp": !!float 0.1
  description: "quoted \t text"
vary:
  "ship.multisine.roll[].amp": {grid: [0.01, !!float 2e-2]}
  ? ship.multisine.roll[1].freq_hz
  : same_as: "shi.nanp&multisine.roll[0].amp"
