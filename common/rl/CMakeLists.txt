# rl: rollouts and their collector, advantages, the A2C loss and update, policy weights,
# checkpoints, training state and progress, the a2c and train options.
# May depend on: base, config, sim, nn; proto (policy, checkpoint), spdlog.
dronerl_folder_library(dronerl_rl dronerl_sim dronerl_nn proto spdlog::spdlog)
