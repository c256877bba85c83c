# The preset "paper": the paper's MPO (Mishra et al. 2019, shared/reference/mpo.md), every field in
# which the project's defaults depart from it set back. The paper's learner ran free, data-limited
# by its actor's pace, at no fixed ratio: 1/8 gradient steps per env step is Acme's (32 samples
# per insert at batch 256).
policy_layers: [256, 256, 256]
critic_layers: [512, 512, 256]
policy_learning_rate: 1.0e-4
critic_learning_rate: 1.0e-4
epsilon_mean: 2.5e-3
divide_epsilon_mean_by_action_dim: false
target_update_period: 250
learner_steps_per_env_step: 0.125
