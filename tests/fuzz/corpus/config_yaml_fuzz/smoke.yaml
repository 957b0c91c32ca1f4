# A few seconds of everything, for tests: a small town, few routes, short runs.
env:
  kind: drone
  routes:
    train_routes: 200
    eval_routes: 50
train:
  num_envs: 4
  total_env_steps: 4000
  max_wall_s: 20
  log_every_s: 1
