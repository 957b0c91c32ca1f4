# configs/default.yaml's task and recipe with five range sensors instead of the paper's two:
# front, bottom, left, right and up, each body-fixed (tilting with pitch and roll), all with
# the default range (0.2-40 m) and noise (sigma 0.2 m). The observation is 15 floats: the
# paper's 10 state floats, then the five distances in this list's order (`dronerl config
# --config configs/sensors5.yaml` prints the layout). A checkpoint trained here refuses a
# config with another suite, and the reverse.
# Trains on town 1 only (town seeds >= 1,000,000 are held out).
env:
  kind: drone
  sensors:
    range:
      - {name: front, direction: [1, 0, 0]}
      - {name: bottom, direction: [0, 0, -1]}
      - {name: left, direction: [0, 1, 0]}
      - {name: right, direction: [0, -1, 0]}
      - {name: up, direction: [0, 0, 1]}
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
