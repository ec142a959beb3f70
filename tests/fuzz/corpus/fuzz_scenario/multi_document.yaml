sim:
  duration_s: 1
---
sim:
  duration_s: 2
...
