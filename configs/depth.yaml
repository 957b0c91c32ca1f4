# configs/default.yaml's task and recipe with a depth grid beside the paper's two range
# sensors: 16 x 4 rays over a 90 x 30 degree field of view around the body's +x axis
# (equiangular, body-fixed, the range sensors' 0.2-40 m and noise), appended to the frame
# row-major from the top-left ray. The observation is 76 floats: the 10 state floats, front,
# bottom, then depth[0,0] .. depth[3,15] (`dronerl config --config configs/depth.yaml` prints
# the layout). The grid's rays are cast by geometry against the town's exact shapes
# (common/sim/ray_caster.h, ~0.13 us a ray against Bullet's ~1.4 us), so this env steps at
# about 130,000 steps/s on one core, against ~450,000 for the default (docs/performance.md).
# Trains on town 1 only (town seeds >= 1,000,000 are held out).
env:
  kind: drone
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
  num_envs: 32
  total_env_steps: 20000000
  max_wall_s: 1200
  log_every_s: 10
  checkpoint_every_iters: 5000
eval:
  every_iters: 1000            # greedy check on training routes -> best.pb
  routes_during_training: 200
