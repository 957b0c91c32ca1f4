# The paper's setting: the drone town, A2C with two distance sensors. Every field not named
# here keeps its documented default (see `build/bin/dronerl config --config configs/default.yaml`).
#
# A2C hyperparameters tuned for the drone task on a 2-core machine (20 minutes, serial); SB3's
# defaults (n_steps 5, 16 envs, 64x64, constant lr) plateau near 40% greedy success here:
# - network [128, 128]: 64x64 saturates (greedy 41% -> 45% at 10M steps with 128x128);
# - 32 envs x n_steps 8 with GAE 0.95: a 256-step batch per update and lower-variance
#   advantages (60% -> 70% greedy on the eval routes in the same 20 minutes);
# - ent_coef 0.001: a little exploration pressure; 0.01 kept the policy too random to fly
#   between buildings;
# - learning rate 7e-4 annealed linearly to zero at total_env_steps (the budget one 20-minute
#   run reaches on a shared 2-core machine).
env:
  kind: drone
network:
  hidden: [128, 128]
a2c:
  n_steps: 8
  gae_lambda: 0.95
  ent_coef: 0.001
  learning_rate: 0.0007
  lr_schedule: linear
train:
  num_envs: 32
  total_env_steps: 20000000
  max_wall_s: 1200
  log_every_s: 10
  checkpoint_every_iters: 5000
eval:
  every_iters: 1000            # greedy check on training routes -> best.pb
  routes_during_training: 200
