# worker: the worker process only: its client (hello, rollouts, weights, heartbeats) and the
# evaluation task runner.
# May depend on: app and every common/ library below it, proto; never on learner/.
dronerl_folder_library(worker dronerl_app CLI11::CLI11)
add_executable(dronerl-worker worker_main.cc)
target_link_libraries(dronerl-worker PRIVATE worker)
