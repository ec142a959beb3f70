base: no-such.yaml
seeds: 2
