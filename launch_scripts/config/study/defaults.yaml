# run_study.py --preset defaults: the grid alone; every hyper-parameter, the evaluation schedule
# and the checkpoint period are train_move's own defaults (the fixed evaluation set).
grid:
  tasks: [walk, run]
  batches: [256]
  conditions: [normal, augmented]
  seeds: [501, 502, 503]
run:
  env_steps: 500000
settings: {}
