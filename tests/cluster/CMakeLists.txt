# Cluster tests with real daemons and namespaces: shell scripts that skip (exit 77) with a
# clear message where this machine cannot run them.
add_test(NAME ClusterSlurmTest
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set_tests_properties(ClusterSlurmTest PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180
                     RUN_SERIAL TRUE)
add_test(NAME ClusterSlurmMultiNodeTest
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_multinode_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set_tests_properties(ClusterSlurmMultiNodeTest PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 150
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
# Container tests (podman): behind DRONERL_SLOW_TESTS=1, since the first builds the image of
# deploy/Dockerfile (10-40 min on 2 cores, longer when they are busy; the second takes it from
# podman's layer cache).
foreach(t IN ITEMS Containers:containers_test KubePlay:kube_play_test)
  string(REPLACE ":" ";" parts ${t})
  list(GET parts 0 name)
  list(GET parts 1 script)
  add_test(NAME Cluster${name}Test
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script}.sh ${PROJECT_SOURCE_DIR})
  set_tests_properties(Cluster${name}Test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 5400
                       RUN_SERIAL TRUE)
endforeach()
add_test(NAME ClusterSecurityFailClosedTest
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/security_fail_closed_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set_tests_properties(ClusterSecurityFailClosedTest PROPERTIES TIMEOUT 60)
add_test(NAME ClusterChaosSmokeTest
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/chaos_smoke_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set_tests_properties(ClusterChaosSmokeTest PROPERTIES TIMEOUT 120)
add_test(NAME ClusterPrometheusScrapeTest
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/prometheus_scrape_test.py ${PROJECT_SOURCE_DIR}
                 ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set_tests_properties(ClusterPrometheusScrapeTest PROPERTIES TIMEOUT 180)
# `dronerl bench cluster` itself, 2 emulated hosts x 2 workers (network namespaces, tbf).
add_test(NAME ClusterBenchTest
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/cluster_bench_test.py ${PROJECT_SOURCE_DIR}
                 ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set_tests_properties(ClusterBenchTest PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 420 RUN_SERIAL TRUE)
