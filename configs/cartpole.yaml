# Classic CartPole-v1: proves the A2C learner on a task with a known answer (return 500).
env:
  kind: cartpole
train:
  total_env_steps: 500000
