# What both sides use: config, networks, the drone world and sensors, the planner, wire helpers.
dronerl_folder_library(common proto cppzmq Eigen3::Eigen dronerl_bullet spdlog::spdlog yaml-cpp
                       Threads::Threads)
target_include_directories(common PUBLIC ${PROJECT_SOURCE_DIR})
# Inference's arithmetic must be the same on every path and CPU (see the file's header).
set_source_files_properties(affine_rows.cc PROPERTIES COMPILE_OPTIONS "-O3;-ffp-contract=off")
