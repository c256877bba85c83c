# run_study.py --preset study: the report's 100k-step grid, about an hour and a half on two
# dedicated cores (a 100k-step run is 3-4 CPU minutes plus its evaluation episodes on a Zen 5:
# quadruped_mpo/doc/benchmarks.md). Shorter, more frequent evaluations than the defaults'.
grid:
  tasks: [walk, run]
  batches: [256, 512]
  conditions: [normal, augmented]
  seeds: [0, 1, 2, 3, 4]
run:
  env_steps: 100000
  checkpoint_every: 10000
settings:
  evaluation_interval: 5
  evaluation_episodes: 10
