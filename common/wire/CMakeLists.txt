# wire: the codecs between the libraries' types (rollouts, policy weights, route results) and
# the proto/ messages, with the bounds every decode checks before it parses (the trust
# boundary of every socket). No sockets: net carries the bytes.
# May depend on: base, config, sim, nn, plan, rl, agents; proto.
dronerl_folder_library(dronerl_wire dronerl_agents proto)
