# The main job's recipe (deploy/run-main-job.sh): configs/recurrent_multitown.yaml's policy
# (the paper's two-sensor actor with a GRU core of 64 floats after one 128-wide tanh layer; a
# critic that also reads the 16 x 4 depth grid; sampled actions; 200 training towns, a town
# drawn per episode) for 50M env steps: a learner and two workers train them in 805-825 s on
# a 2-core machine (about 62,000 env steps/s with the periodic checks), inside the main job's
# 1,020 s of training. The learning rate anneals to zero at 50M and the run ends by its steps,
# not by the clock, so a faster machine prints the same table; the main job flies the last
# checkpoint. 2026-12-24, three seeds: 80.6 % reached (77.7-84.0), 16.8 % obstacle crashes,
# flights 1.23x A*'s; 79.1 % pooled on held-out towns 1000000-1000009 (worst town 64.4 %).
# Figures: docs/results/recurrent-policy.md.
# configs/default.yaml, the paper's feed-forward A2C, stays: MAIN_JOB_CONFIG=configs/default.yaml.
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
  total_env_steps: 50000000
  max_wall_s: 1800
  log_every_s: 10
  checkpoint_every_iters: 19532  # every 5M env steps at 32 envs: tools/checkpoint_curve.py
  keep_checkpoints: 20
eval:
  every_iters: 1000            # sampled check on training routes of 10 training towns -> best.pb
  routes_during_training: 200
  sample_actions: true
