# app: what only the programs see: the Config aggregate of every library's options (read,
# overridden and written as one YAML document).
# May depend on: base, config, sim, nn, plan, rl, agents, net; yaml-cpp.
dronerl_folder_library(dronerl_app dronerl_agents dronerl_net)
