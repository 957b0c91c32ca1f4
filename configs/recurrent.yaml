# The paper's two-sensor actor with memory: configs/asymmetric.yaml's privileged critic (the
# 16 x 4 depth grid feeds the critic only; the flying actor reads the paper's 12 floats) with a
# GRU core of 64 floats in each network after one 128-wide tanh layer (network.recurrent,
# docs/configuration.md). Actions are drawn from the actor's distribution, as asymmetric.yaml's.
# Three seeds at the default budget (20M env steps, 2026-12-24, docs/results/recurrent-policy.md):
# 79.9 % on the default town (79.6-80.2) and 75.6 % pooled, 63.7 % worst, on held-out towns
# 1000000-1000009, against 78.8 / 72.3 / 61.4 for asymmetric.yaml and 73.5 / 70.4 / 57.8 for
# default.yaml (three seeds each). Its flights are slower (33-38 s mean against A*'s 21 s);
# they shorten with more steps (23 s from 60M on), and the default town reaches 88.5 % at 140M
# while held-out towns stay near 71 %: one training town is what more compute overfits to.
# Trains on town 1 only.
env:
  kind: drone
  sensors:
    depth:
      width: 16
      height: 4
      horizontal_fov_deg: 90
      vertical_fov_deg: 30
      critic_only: true
network:
  hidden: [128]
  recurrent:
    kind: gru
    size: 64
a2c:
  n_steps: 8
  gae_lambda: 0.95
  ent_coef: 0.001
  learning_rate: 0.0007
  lr_schedule: linear
train:
  num_envs: 32
  total_env_steps: 20000000
  max_wall_s: 1800
  log_every_s: 10
  checkpoint_every_iters: 5000
eval:
  every_iters: 1000            # sampled check on training routes -> best.pb
  routes_during_training: 200
  sample_actions: true
