# The learner: A2C update, rollout barrier, evaluation scheduler, status server.
dronerl_folder_library(learner common cppzmq)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/learner_main.cc)
  add_executable(dronerl-learner learner_main.cc)
  target_link_libraries(dronerl-learner PRIVATE learner worker CLI11::CLI11)
endif()
