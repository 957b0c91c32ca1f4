# configs/default.yaml's task and recipe in wind: a steady 3 m/s crosswind (towards +y, the
# drone's left) and a 1 m/s tailwind, plus gusts (Ornstein-Uhlenbeck, 1.5 m/s horizontal and
# 0.5 m/s vertical stdev, 3 s correlation time) drawn afresh for every episode from its seed.
# The observation is the paper's: the drone feels the wind only through its motion.
# - drone.drag_per_s 0.3 (default 0.05): wind acts through the drag alone, and 0.05/s would
#   make a 3 m/s wind a 0.15 m/s^2 push, hardly felt; 0.3/s is nearer a small quadrotor's rotor
#   drag. The controller feeds the drag of the ground velocity forward, so still-air flight is
#   unchanged by it.
# - drone.velocity_integral_gain_per_s2 1.0: integral action (critically damped with the
#   velocity gain of 2/s), so the controller holds its set-point in a steady wind instead of
#   drifting at drag * wind / gain.
# Trains on town 1 only (town seeds >= 1,000,000 are held out).
env:
  kind: drone
  drone:
    drag_per_s: 0.3
    velocity_integral_gain_per_s2: 1.0
  wind:
    steady_mps: [1.0, 3.0, 0.0]
    gust_sigma_mps: 1.5
    gust_vertical_sigma_mps: 0.5
    gust_correlation_s: 3.0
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
