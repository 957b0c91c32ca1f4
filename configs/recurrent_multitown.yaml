# configs/recurrent.yaml's recipe (the paper's two-sensor actor with a GRU core, a critic that
# also reads the 16 x 4 depth grid, sampled actions) trained across 200 towns (seeds 1-200, a
# town drawn per episode) for ten times the default budget: the recipe along which more compute
# buys success on towns it never saw. Two seeds, 2026-12-24 (docs/results/recurrent-policy.md):
# held-out towns 1000000-1000009 pooled 74.2 / 63.7 % at 20M env steps, 79.7 / 82.5 % at 200M
# (worst town 54.8 -> 65.4 %, 55.4 -> 70.6 %); the default town 63-82 % along the runs,
# flights 23 s from 100M on.
# With one training town (configs/recurrent.yaml) the same budget stays at 69-73 % held-out.
# 2,752 s here with `dronerl train --workers 2 --set train.num_envs=16` (two 16-env workers).
env:
  kind: drone
  town:
    train_seeds: [1, 200]
  routes:
    train_routes: 1000       # per town: 200,000 training routes in all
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
  total_env_steps: 200000000
  max_wall_s: 14400
  log_every_s: 10
  checkpoint_every_iters: 78125  # every 20M env steps at 32 envs: tools/checkpoint_curve.py
  keep_checkpoints: 100
eval:
  every_iters: 1000            # sampled check on training routes of 10 training towns -> best.pb
  routes_during_training: 200
  sample_actions: true
