# learner: the learner process only: its server (control, weights and status sockets), the
# rollout barrier, the worker registry, the evaluation scheduler, pool evaluation, the training
# session that serial mode shares, the run directory.
# May depend on: app and every common/ library below it, proto; never on worker/.
# The metrics endpoint's HTTP server is its own (learner/metrics_server.cc says why).
dronerl_folder_library(learner dronerl_app CLI11::CLI11)
add_executable(dronerl-learner learner_main.cc)
target_link_libraries(dronerl-learner PRIVATE learner)

# The dashboard (GET / on the metrics port): the page's files in dashboard/ and Debian's
# libjs-d3 (d3 v3), embedded at build time into a generated source, so the learner is
# self-contained (no file to find at run time, no JavaScript package in the container image)
# and serves exactly the d3 the browser test ran against.
find_file(DRONERL_D3_JS d3.min.js PATHS /usr/share/javascript/d3 NO_DEFAULT_PATH)
if(NOT DRONERL_D3_JS)
  message(FATAL_ERROR "/usr/share/javascript/d3/d3.min.js not found: install libjs-d3 "
                      "(bash deploy/install-deps.sh)")
endif()
file(GLOB dashboard_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dashboard/*.html
     ${CMAKE_CURRENT_SOURCE_DIR}/dashboard/*.js ${CMAKE_CURRENT_SOURCE_DIR}/dashboard/*.css)
list(APPEND dashboard_files ${DRONERL_D3_JS})
list(JOIN dashboard_files "|" dashboard_files_joined)
set(dashboard_embedded ${CMAKE_CURRENT_BINARY_DIR}/dashboard_assets_embedded.cc)
add_custom_command(
  OUTPUT ${dashboard_embedded}
  COMMAND ${CMAKE_COMMAND} -DOUT=${dashboard_embedded} "-DFILES=${dashboard_files_joined}" -P
          ${CMAKE_CURRENT_SOURCE_DIR}/dashboard/embed_assets.cmake
  DEPENDS ${dashboard_files} ${CMAKE_CURRENT_SOURCE_DIR}/dashboard/embed_assets.cmake
  COMMENT "Embedding the dashboard's files"
  VERBATIM)
target_sources(learner PRIVATE ${dashboard_embedded})
