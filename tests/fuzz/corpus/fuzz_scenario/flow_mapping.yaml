{sim: {duration_s: 1, dt_s: 0.01}, ship: {kind: static}, initial: {euler_rad: [0, 0.1, 0]}}
