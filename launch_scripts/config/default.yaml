# The preset "default": the project's own settings, which are the hyper-parameter tables'
# (quadruped_mpo/include/quadruped_mpo/core/mpo_fields.h, agent/agent_fields.h); `rosrun quadruped_mpo
# train_move --help` lists each with its value. It sets nothing: a copy of this file is where a
# user's own settings start. Keys are the fields' names (the learner node's ~parameters, train_move's
# flags without the dashes); lists as YAML sequences, e.g. critic_layers: [256, 256].
{}
