# learner: the learner process only: its server (control, weights and status sockets), the
# rollout barrier, the worker registry, the evaluation scheduler, pool evaluation, the training
# session that serial mode shares, the run directory.
# May depend on: every common/ library and proto; never on worker/.
dronerl_folder_library(learner dronerl_net CLI11::CLI11)
add_executable(dronerl-learner learner_main.cc)
target_link_libraries(dronerl-learner PRIVATE learner)
