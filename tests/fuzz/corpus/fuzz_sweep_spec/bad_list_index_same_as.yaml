base: s.yaml
vary:
  ship.multisine.roll[5].amp: {grid: [0.1]}
  ship.multisine.heave[0].amp:
    same_as: "ship.multisine.roll[0].amp"
