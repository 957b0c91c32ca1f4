# The worker: env loop, policy agent, A* agent.
dronerl_folder_library(worker common cppzmq)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/worker_main.cc)
  add_executable(dronerl-worker worker_main.cc)
  target_link_libraries(dronerl-worker PRIVATE worker CLI11::CLI11)
endif()
