# What both sides use: config, networks, the drone world and sensors, the planner, wire helpers.
dronerl_folder_library(common proto cppzmq Eigen3::Eigen dronerl_bullet spdlog::spdlog yaml-cpp
                       Threads::Threads)
target_include_directories(common PUBLIC ${PROJECT_SOURCE_DIR})
