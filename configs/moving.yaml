# configs/default.yaml's task and recipe with moving obstacles: 8 balls and cylinders (env.town.
# moving, taking turns) on paths drawn from the town seed, back and forth along a segment or
# round a circle (6-20 m across) at 0.5-2 m/s, each path in free space inside the town:
# clear of the start and finish zones, of every building, ball and cylinder, and of each
# other's paths by 2 m. Balls (radius 0.75-1.5 m) fly at route altitudes; cylinders (radius
# 0.5-1 m) stand on the ground and rise above them. A crash into one is an obstacle crash.
# Positions are a pure function of an episode's sim time, so runs repeat by seed.
# The static town is configs/default.yaml's, obstacle for obstacle.
env:
  kind: drone
  town:
    moving:
      count: 8
      min_speed_mps: 0.5
      max_speed_mps: 2.0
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
  astar:
    map_decay_s: 3.0           # forget a LiDAR hit seen empty and not hit again for 3 s
    evade_m: 3.0               # back away from the nearest hit inside 3 m (docs/results/harder-worlds.md)
