# base: the Status type, the thread team, idle-priority threads, child processes, stop
# signals, SplitMix64 and the build line.
# May depend on: the C++ standard library only.
dronerl_folder_library(dronerl_base Threads::Threads)
# The build line of this tree (the top-level CMakeLists.txt), generated at configure time.
configure_file(build_info.cc.in ${CMAKE_CURRENT_BINARY_DIR}/build_info.cc @ONLY)
target_sources(dronerl_base PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/build_info.cc)
