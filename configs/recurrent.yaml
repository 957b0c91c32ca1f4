# The paper's two-sensor actor with memory: configs/asymmetric.yaml's privileged critic (the
# 16 x 4 depth grid feeds the critic only; the flying actor reads the paper's 12 floats) with a
# GRU core of 64 floats in each network after one 128-wide tanh layer (network.recurrent,
# docs/configuration.md). Actions are drawn from the actor's distribution, as asymmetric.yaml's.
# One seed at the default budget (20M env steps, 2026-12-18, docs/results/recurrent-policy.md):
# 80.0 % on the default town and 74.5 % pooled, 63.7 % worst, on held-out towns
# 1000000-1000009, against 78.8 / 72.3 / 61.4 for asymmetric.yaml (three seeds) and
# 73.5 / 70.4 / 57.8 for default.yaml. Its flights are slower (38 s mean against A*'s 21 s);
# at twice the budget (--set train.total_env_steps=40000000) the last checkpoint reached 80.7 %
# and 76.2 / 65.3 on held-out towns, flying in 26.5 s.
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
