# tools: the dronerl command line (train, eval, status, plan, report, bench, keygen, ...).
# May depend on: everything.
dronerl_folder_library(tools bench learner worker CLI11::CLI11)
add_executable(dronerl dronerl_main.cc)
target_link_libraries(dronerl PRIVATE tools)
# `dronerl replay` runs tools/replay.py from beside the program (else from this source tree).
target_compile_definitions(tools PRIVATE DRONERL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
configure_file(replay.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/replay.py COPYONLY)
