# base: the Status type, the thread team, idle-priority threads, child processes, stop
# signals, SplitMix64, the build line and the JSON writer.
# May depend on: the C++ standard library and nlohmann-json (header only).
dronerl_folder_library(dronerl_base Threads::Threads nlohmann_json::nlohmann_json)
# The build line of this tree (the top-level CMakeLists.txt), generated at configure time.
configure_file(build_info.cc.in ${CMAKE_CURRENT_BINARY_DIR}/build_info.cc @ONLY)
target_sources(dronerl_base PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/build_info.cc)
