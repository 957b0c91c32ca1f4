# learner: the learner process only: its server (control, weights and status sockets), the
# rollout barrier, the worker registry, the evaluation scheduler, pool evaluation, the training
# session that serial mode shares, the run directory.
# May depend on: app and every common/ library below it, proto; never on worker/.
# The metrics endpoint's HTTP server is its own (learner/metrics_server.cc says why).
dronerl_folder_library(learner dronerl_app CLI11::CLI11)
add_executable(dronerl-learner learner_main.cc)
target_link_libraries(dronerl-learner PRIVATE learner)
