# The libraries the programs are built from, one folder and one target each. Dependencies
# point one way, bottom up (deploy/check-layout.sh checks every #include and every link line):
#   base, config            the Status type and threads; the Visit/YAML options machinery
#   sim, nn, plan           env and physics; networks; grid planning (never each other)
#   rl                      rollouts, the A2C update, checkpoints          (uses sim, nn)
#   agents                  policy and A* agents, route evaluation         (uses rl, plan)
#   wire | net              codecs to proto/ messages (uses agents and below) | sockets and
#                           security (uses base and config only): side by side, never each other
#   app                     Config, and clients that use both wire and net (the status client)
# Each may use those above it in this list; only the programs (learner, worker, tools, bench,
# python) may use app.
add_subdirectory(base)
add_subdirectory(config)
add_subdirectory(sim)
add_subdirectory(nn)
add_subdirectory(plan)
add_subdirectory(rl)
add_subdirectory(agents)
add_subdirectory(wire)
add_subdirectory(net)
add_subdirectory(app)
