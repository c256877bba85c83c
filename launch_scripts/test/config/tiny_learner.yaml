# The rostests' learner: tiny networks learning from the 50th transition, an evaluation block of
# one episode after every 2 training episodes, 8 gradient steps per env step (which paces the
# sims to a few hundred steps a second: the tests that act on a sim mid-episode get their window).
# The graph's learner loads it (config:=) and the in-process run it is compared with reads it too
# (train_move --config), so both run with it.
learner_steps_per_env_step: 8
batch_size: 16
policy_layers: [16, 16]
critic_layers: [16, 16]
min_replay_size: 50
evaluation_interval: 2
evaluation_episodes: 1
policy_learning_rate: 1.0e-3
critic_learning_rate: 1.0e-3
