# run_study.py --preset small: the end-to-end test's grid, seconds on 2 cores (tiny networks,
# 50-step episodes). grid: the runs; run: train_move's budget and run options; settings: the
# agent's fields where they differ from the project's defaults (train_move --config).
grid:
  tasks: [walk, run]
  batches: [256, 512]
  conditions: [normal, augmented]
  seeds: [0, 1]
run:
  env_steps: 600
  episode_steps: 50
  checkpoint_every: 200
settings:
  policy_layers: [16, 16]
  critic_layers: [16, 16]
  num_samples: 8
  min_replay_size: 100
  evaluation_interval: 3
  evaluation_episodes: 1
