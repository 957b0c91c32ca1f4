# Cluster tests with real daemons and namespaces: shell scripts that skip (exit 77) with a
# clear message where this machine cannot run them.
add_test(NAME ClusterSlurmTest
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set_tests_properties(ClusterSlurmTest PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180
                     RUN_SERIAL TRUE)
add_test(NAME ClusterK8sManifestsTest
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/k8s_manifests_test.py ${PROJECT_SOURCE_DIR}
                 ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set_tests_properties(ClusterK8sManifestsTest PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 60)
add_test(NAME ClusterSecurityProcessesTest
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/security_processes_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set_tests_properties(ClusterSecurityProcessesTest PROPERTIES TIMEOUT 120)
add_test(NAME ClusterMultiHostTest
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/multihost_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set_tests_properties(ClusterMultiHostTest PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 150
                     RUN_SERIAL TRUE)
add_test(NAME ClusterPrometheusScrapeTest
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/prometheus_scrape_test.py ${PROJECT_SOURCE_DIR}
                 ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set_tests_properties(ClusterPrometheusScrapeTest PROPERTIES TIMEOUT 180)
