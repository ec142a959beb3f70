vary: [1, 2]
seeds: [3]
pass: 1
set: 2
