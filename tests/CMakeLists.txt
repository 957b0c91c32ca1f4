# GoogleTest unit and integration tests: every *_test.cc joins one binary.
file(GLOB test_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
add_executable(dronerl_tests ${test_srcs})
target_link_libraries(dronerl_tests PRIVATE tools GTest::gtest_main)
target_compile_definitions(dronerl_tests PRIVATE
  DRONERL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  DRONERL_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
include(GoogleTest)
gtest_discover_tests(dronerl_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
add_subdirectory(cluster)
