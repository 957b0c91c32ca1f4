# agents: the policy agent, the A* agent (LiDAR grid map, path follower, known-town grid),
# flying a route, the evaluation report, the eval and A* options.
# May depend on: base, config, sim, nn, plan, rl.
dronerl_folder_library(dronerl_agents dronerl_rl dronerl_plan)
