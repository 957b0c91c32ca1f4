# relay: dronerl-relay, one per host: the learner's weights broadcast, received once and
# republished to the host's workers (the ZeroMQ guide's proxy pattern).
# May depend on: base, config, net, proto, app; learner/ and worker/ never depend on it.
dronerl_folder_library(relay dronerl_net dronerl_base CLI11::CLI11)
add_executable(dronerl-relay relay_main.cc)
target_link_libraries(dronerl-relay PRIVATE relay)
