# The libraries both processes are built from, one folder and one target each. Dependencies
# point one way (deploy/check-layout.sh checks every #include):
#   base -> config -> sim, nn, plan -> rl -> agents -> net
# (each may use those to its left; sim, nn and plan do not use each other).
add_subdirectory(base)
add_subdirectory(config)
add_subdirectory(sim)
add_subdirectory(nn)
add_subdirectory(plan)
add_subdirectory(rl)
add_subdirectory(agents)
add_subdirectory(net)
add_subdirectory(app)
