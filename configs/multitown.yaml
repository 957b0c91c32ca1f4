# The paper's task and sensors, trained across 200 towns (seeds 1-200, a town drawn per
# episode) instead of one, so the policy meets many layouts; evaluation still flies town
# env.town.seed (1, the paper's setting) or, with `dronerl eval --towns`, any others.
# Seeds from 1,000,000 up are held out: never trained on (training refuses them).
# Everything else is configs/default.yaml's recipe.
env:
  kind: drone
  town:
    train_seeds: [1, 200]
  routes:
    train_routes: 1000       # per town: 200,000 training routes in all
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
  every_iters: 1000            # greedy check on training routes of 10 training towns -> best.pb
  routes_during_training: 200
