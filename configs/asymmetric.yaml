# The paper's drone, trained with a privileged critic: configs/depth.yaml's 16 x 4 depth grid
# feeds the critic only (env.sensors.depth.critic_only), so the actor, the policy that flies,
# reads the paper's 12 floats (GPS-relative position, velocity, attitude, altitude, front and
# bottom distance); the grid is cast in training and evaluation but never read by the actor,
# and `dronerl export` leaves it off the drone. The actor's actions are drawn from its
# distribution (eval.sample_actions), in the periodic check behind best.pb and in `dronerl
# eval`: this actor's greedy action is unreliable (one seed of two reached 34 % greedy,
# 79 % sampled). Three seeds at the default budget: 78.8 % on the default town, 72.3 % pooled
# and 61.4 % in the worst of held-out towns 1000000-1000009, against 73.5 / 70.4 / 57.8 for
# configs/default.yaml (docs/results/asymmetric-actor-critic.md). Trains on town 1 only.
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
  every_iters: 1000            # sampled check on training routes -> best.pb
  routes_during_training: 200
  sample_actions: true
