# Eight drones in one town (env.swarm.drones), trained together with shared parameters on the
# main job's budget in drone-steps: 4 worlds x 8 drones = the default recipe's 32 rows per
# step, its network and its A2C settings. Each drone also hears its 2 nearest neighbours
# (env.sensors.neighbours: their position and velocity relative to it, 12 floats after the
# range sensors); see docs/task.md (Swarms) and docs/results/swarms.md.
env:
  kind: drone
  swarm:
    drones: 8
  sensors:
    neighbours: 2
network:
  hidden: [128, 128]
a2c:
  n_steps: 8
  gae_lambda: 0.95
  ent_coef: 0.001
  learning_rate: 0.0007
  lr_schedule: linear
train:
  num_envs: 4
  total_env_steps: 20000000
  max_wall_s: 1200
  log_every_s: 10
  checkpoint_every_iters: 5000
eval:
  every_iters: 1000            # greedy check on training routes (flown as swarms) -> best.pb
  # 63 swarms of 8: a swarm's check is noisier than one drone's, and picking the best of 78
  # noisy checks favours a lucky one (3 seeds: 70.0 / 68.2 / 69.8 % against 70.0 / 68.9 /
  # 66.1 % with 200 routes; docs/results/swarms.md)
  routes_during_training: 504
  astar:                       # the other drones move: the moving-obstacle settings
    map_decay_s: 3.0           # forget a LiDAR hit seen empty and not hit again for 3 s
    evade_m: 3.0               # back away from the nearest hit inside 3 m
