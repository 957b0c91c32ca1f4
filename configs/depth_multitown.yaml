# The depth-grid drone that generalizes: configs/depth.yaml's 16 x 4 depth grid beside the
# paper's two range sensors, trained on 200 towns (seeds 1-200, 1,000 training routes each,
# one town drawn per episode) with 64 envs for 40M env steps, twice the default budget.
# Measured here (serial, 3 training seeds, best.pb on held-out towns 1000000-1000009, 1,000
# eval routes each): 89.0 % reached pooled, 84.0 % in the worst town (docs/results/
# depth-grid.md). About 12-14 min of training on this 2-core machine.
# Town seeds >= 1,000,000 are held out: training refuses them.
env:
  kind: drone
  town:
    train_seeds: [1, 200]
  routes:
    train_routes: 1000
  sensors:
    depth:
      width: 16
      height: 4
      horizontal_fov_deg: 90
      vertical_fov_deg: 30
network:
  hidden: [128, 128]
a2c:
  n_steps: 8
  gae_lambda: 0.95
  ent_coef: 0.001
  learning_rate: 0.0007
  lr_schedule: linear
train:
  num_envs: 64
  total_env_steps: 40000000
  max_wall_s: 3600
  log_every_s: 10
  checkpoint_every_iters: 5000
eval:
  every_iters: 1000            # greedy check on the first 10 training towns -> best.pb
  routes_during_training: 200
