# app: what only the programs (learner, worker, tools, bench, python) see: the Config aggregate
# of every library's options (read, overridden and written as one YAML document), and clients
# that need both the codecs and the sockets, such as the status client.
# May depend on: base, config, sim, nn, plan, rl, agents, wire, net; proto.
dronerl_folder_library(dronerl_app dronerl_wire dronerl_net)
