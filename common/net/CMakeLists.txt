# net: ZeroMQ sockets, CURVE keys, the ZAP allow-list, socket security, the cluster and
# security options, the wire codecs of
# rollouts and evaluation results, the status client.
# May depend on: base, config, sim, nn, plan, rl, agents; proto (wire), cppzmq, spdlog.
dronerl_folder_library(dronerl_net dronerl_agents proto cppzmq spdlog::spdlog)
