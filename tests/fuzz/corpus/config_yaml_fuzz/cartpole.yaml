# Classic CartPole-v1: proves the A2C learner on a task with a known answer (return 500).
# Hyperparameters of the RL Baselines3 Zoo's A2C for CartPole-v1 (8 envs, SB3 defaults).
env:
  kind: cartpole
network:
  normalize_observations: false
a2c:
  n_steps: 5
  ent_coef: 0.0
train:
  num_envs: 8
  total_env_steps: 500000
  max_wall_s: 600
  success_window: 100  # the bar: mean return over the last 100 episodes
  log_every_s: 0.25
  checkpoint_every_iters: 5000
