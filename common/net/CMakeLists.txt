# net: transport and its security: ZeroMQ sockets, CURVE keys, the ZAP allow-list, socket
# security, the cluster and security options. Bytes only: the codecs are wire's.
# May depend on: base, config; proto; cppzmq, spdlog.
dronerl_folder_library(dronerl_net dronerl_config cppzmq spdlog::spdlog)
