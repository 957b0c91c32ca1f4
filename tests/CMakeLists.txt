# GoogleTest unit and integration tests: one binary per library, tests/<library>/*_test.cc,
# linking only that library and what it depends on (a planner change relinks the planner's
# tests, and those link neither Bullet nor ZeroMQ). tests/system/ starts real learner and
# worker processes; tests/cluster/ runs real daemons, namespaces and containers.
include(GoogleTest)
function(dronerl_test_binary folder)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cc)
  set(name dronerl_${folder}_tests)
  add_executable(${name} ${srcs})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    DRONERL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DRONERL_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

dronerl_test_binary(base dronerl_base)
dronerl_test_binary(config dronerl_config)
dronerl_test_binary(sim dronerl_sim)
dronerl_test_binary(plan dronerl_plan)
dronerl_test_binary(rl dronerl_rl)
dronerl_test_binary(agents dronerl_agents)
dronerl_test_binary(wire dronerl_wire)
dronerl_test_binary(net dronerl_net)
dronerl_test_binary(app dronerl_app)
dronerl_test_binary(learner learner)
# The metrics tests scrape with Debian's cpp-httplib client, a second HTTP implementation.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
target_link_libraries(dronerl_learner_tests PRIVATE PkgConfig::HTTPLIB)
dronerl_test_binary(tools tools)
dronerl_test_binary(system tools)
# Tests that run the programs need them built first.
foreach(t net learner tools system)
  add_dependencies(dronerl_${t}_tests dronerl dronerl-learner dronerl-worker dronerl-relay)
endforeach()

# A real dronerl-learner's /metrics against an endless request line (its RSS read from /proc)
# and 300 idle connections, over raw sockets.
add_test(NAME MetricsFloodTest
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/system/metrics_flood_test.py
                 ${PROJECT_SOURCE_DIR} ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set_tests_properties(MetricsFloodTest PROPERTIES TIMEOUT 120)

# The dashboard (GET / on the metrics port) in Debian's headless chromium, driven over the
# DevTools protocol: the steps figure rises, a planted <script> host name stays text, a killed
# worker shows dead; its screenshot is kept as build/test-artefacts/dashboard.png. Debian's
# python3 (its python3-zmq sends the fake worker's hello). Skips (77) only where chromium
# cannot run.
if(EXISTS /usr/bin/python3)
  set(dronerl_debian_python /usr/bin/python3)
else()
  set(dronerl_debian_python python3)
endif()
add_test(NAME DashboardBrowserTest
         COMMAND ${dronerl_debian_python} ${CMAKE_CURRENT_SOURCE_DIR}/system/dashboard_browser_test.py
                 ${PROJECT_SOURCE_DIR} ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                 ${CMAKE_BINARY_DIR}/test-artefacts/dashboard.png)
set_tests_properties(DashboardBrowserTest PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
# A raw ZMTP 3.0 peer floods the learner's key-less sockets with frames marked MORE and never
# the last; the learner's RSS and its status latency are read throughout.
add_test(NAME ZmtpFloodTest
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/system/zmtp_flood_test.py
                 ${PROJECT_SOURCE_DIR} ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set_tests_properties(ZmtpFloodTest PROPERTIES TIMEOUT 120)

add_subdirectory(cluster)
if(DRONERL_PYTHON)
  add_subdirectory(python)
endif()

# The layout's dependency rule is checked, and the checker itself is tested on planted faults
# (some 35 runs of the checker, a fraction of a second each on an idle machine, most of it
# Python's start; a loaded shared machine can stretch that to minutes).
add_test(NAME LayoutCheckTest
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layout/check_layout_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(LayoutCheckTest PROPERTIES TIMEOUT 600)

# Every command README.md and docs/ show is checked against the programs' own option tables
# (their hidden --print-cli-table), and the check itself is tested on planted faults.
add_test(NAME DocCommandsTest
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_doc_commands_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set_tests_properties(DocCommandsTest PROPERTIES TIMEOUT 120)

# The lint (clang-format, clang-tidy) fails on planted faults and passes a clean file.
add_test(NAME LintTest COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lint/lint_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(LintTest PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)

# `dronerl eval --traces K` traces the report's own flights, whole swarms for a swarm.
add_test(NAME EvalTracesTest
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/eval_traces_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set_tests_properties(EvalTracesTest PROPERTIES TIMEOUT 120)

# `dronerl replay` writes an .mp4 that ffprobe reads, from traces with attitude and ranges;
# skips (77) only without ffmpeg or matplotlib.
add_test(NAME ReplayTest
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/replay_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set_tests_properties(ReplayTest PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180)
