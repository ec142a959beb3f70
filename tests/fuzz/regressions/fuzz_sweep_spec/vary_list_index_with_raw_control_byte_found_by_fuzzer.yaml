base: s.yaml
vary:
  ship.multisine.roll[hip.multisine.hdave[].amp:
    sameB_as:
  he[0].amp"
