# The dronerl command-line tool: train, eval, status, plan, report, bench, keygen.
dronerl_folder_library(tools bench learner worker common CLI11::CLI11)
add_executable(dronerl dronerl_main.cc)
target_link_libraries(dronerl PRIVATE tools)
