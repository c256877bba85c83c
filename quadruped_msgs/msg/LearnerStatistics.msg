# What the learner reports after its gradient steps: the learning curve's names (training_statistics.h).
std_msgs/Header header
string condition                 # normal or augmented
uint64 gradient_steps
uint64 environment_steps
uint64 episodes
float64 episode_return           # return of the last finished training episode (NaN if none yet)
float64 evaluation_return        # mean return of the last evaluation block with the mean policy (NaN if none)
float64 critic_loss
float64 policy_loss
float64 kl_mean                  # mean over action dimensions of KL(pi_target || pi_mu)
float64 kl_stddev                # mean over action dimensions of KL(pi_target || pi_sigma)
float64 kl_e_step                # KL(q || pi_target) of the E-step weights
float64 temperature
float64 alpha_mean
float64 alpha_stddev
float64 q_mean
float64 policy_mirror_error      # E||mu(M s) - M mu(s)|| on the last batch
float64 righting_rate            # the last evaluation block's back starts that ended upright (NaN elsewhere)
float64 upright_return           # the last evaluation block's mean return from upright starts (NaN elsewhere)
float64 gradient_steps_per_second
uint64 replay_size
uint64 skipped_updates           # updates refused for a non-finite loss or gradient, so far
uint64 foreign_steps             # steps reached by another action than the learner's (no transition stored), so far
uint64 interrupted_episodes      # episodes cut before their last step (a sim given up, restarted or stopped), so far
uint64 sim_timeouts              # sims' episodes given up for want of a step after the answer went out twice, so far
uint64 sim_failed_resets         # resets of a sim that failed (its host unreachable, its process gone), so far
uint64 sim_restarts              # sims that restarted under the learner (a new EnvStep.session), so far
uint64 sim_broken_episodes       # episodes cut at a gap in a sim's steps (a lost message), so far
