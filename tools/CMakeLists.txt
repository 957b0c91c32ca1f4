# tools: the dronerl command line (train, eval, status, plan, report, bench, keygen, ...).
# May depend on: everything.
dronerl_folder_library(tools bench learner worker CLI11::CLI11)
add_executable(dronerl dronerl_main.cc)
target_link_libraries(dronerl PRIVATE tools)
