# Contract tests: each service started as a real process (same-process endpoints would bypass the
# transports) on a domain of its own, driven over DDS by the test.
add_library(agdds_contract_harness STATIC harness/src/contract_harness.cpp)
target_include_directories(agdds_contract_harness PUBLIC harness/include)
target_link_libraries(agdds_contract_harness PUBLIC agdds_dds agdds_process)
target_compile_definitions(agdds_contract_harness PRIVATE AGDDS_NODE_PACKAGES_DIR="${CMAKE_SOURCE_DIR}/tests/node")

# Zombie segments of crashed runs would confuse the shared-memory checks: clean before and after.
find_program(FASTDDS_CLI fastdds REQUIRED)
add_test(NAME dds_shm_clean_before COMMAND ${FASTDDS_CLI} shm clean)
add_test(NAME dds_shm_clean_after COMMAND ${FASTDDS_CLI} shm clean)
set_tests_properties(dds_shm_clean_before PROPERTIES FIXTURES_SETUP dds_shm LABELS contract)
set_tests_properties(dds_shm_clean_after PROPERTIES FIXTURES_CLEANUP dds_shm LABELS contract)

# agdds_contract_test(NAME n SOURCES ... LIBS ... [SERVICES target ...] [SERIAL] [TIMEOUT s])
# SERVICES: binaries the test starts; their paths reach the test as AGDDS_BIN_<TARGET> definitions.
# SERIAL: the test measures timing or throughput and runs with no other contract test beside it
# (it takes every "dds" slot, tests/CMakeLists.txt; a unit test may still run beside it).
function(agdds_contract_test)
  cmake_parse_arguments(T "SERIAL" "NAME;TIMEOUT" "SOURCES;LIBS;SERVICES" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE agdds_contract_harness ${T_LIBS} GTest::gtest GTest::gtest_main)
  foreach(svc IN LISTS T_SERVICES)
    string(TOUPPER ${svc} SVC)
    target_compile_definitions(${T_NAME} PRIVATE AGDDS_BIN_${SVC}="$<TARGET_FILE:${svc}>")
    add_dependencies(${T_NAME} ${svc})
  endforeach()
  add_test(NAME ${T_NAME} COMMAND ${T_NAME} --gtest_color=no)
  # A fresh clone has no timings yet: SERIAL tests go first, so the unit tests fill the cores they
  # leave idle, then the other contract tests (ctest starts the highest COST first).
  set(slots 1)
  set(cost 100)
  if(T_SERIAL)
    set(slots ${AGDDS_TEST_DDS_SLOTS})
    set(cost 1000)
  endif()
  set_tests_properties(${T_NAME} PROPERTIES TIMEOUT ${T_TIMEOUT} LABELS contract FIXTURES_REQUIRED dds_shm
                       RESOURCE_GROUPS "dds:${slots}" COST ${cost})
endfunction()

# The service skeleton every service is built on (ServiceRuntime), exercised through the
# benchmark responder, the smallest real service of the project.
agdds_contract_test(NAME contract_service_runtime SOURCES test_service_runtime.cpp SERVICES dds_bench SERIAL)
agdds_contract_test(NAME contract_network_isolation SOURCES test_network_isolation.cpp SERVICES dds_bench SERIAL
                    TIMEOUT 180)
agdds_contract_test(NAME contract_arm_sim SOURCES test_arm_sim.cpp LIBS agdds_msg_convert agdds_service_clients SERVICES arm_sim_service
                    TIMEOUT 300)
# The recorder (tools/recorder) against live traffic of the benchmark responder; read back with our
# MCAP reader and, where node and tests/node's packages are installed, with @mcap/core.
agdds_contract_test(NAME contract_recorder SOURCES test_recorder.cpp LIBS agdds_mcap SERVICES dds_bench agdds_record
                    SERIAL TIMEOUT 300)
# agdds_record's split parts (by size, by duration; read by @mcap/core where tests/node's packages are installed, replayed
# as a directory by agdds_play) and a full disk (a tmpfs in a private mount namespace).
agdds_contract_test(NAME contract_recorder_files SOURCES test_recorder_files.cpp LIBS agdds_mcap nlohmann_json::nlohmann_json
                    SERVICES agdds_record agdds_play SERIAL TIMEOUT 120)
# Two agdds_record on one -o: the second refuses (the output lock), the first one's file stays valid.
agdds_contract_test(NAME contract_recorder_lock SOURCES test_recorder_lock.cpp LIBS agdds_mcap SERVICES agdds_record
                    TIMEOUT 120)
# The player (tools/player) replaying files of our MCAP writer and of a live agdds_record run, and
# its guard against a live service (dds_bench echo) on the domain.
agdds_contract_test(NAME contract_player SOURCES test_player.cpp LIBS agdds_mcap SERVICES agdds_play agdds_record dds_bench
                    SERIAL TIMEOUT 300)

# inference_service: maps in, grasp sets and entropy gradients out, bad input refused.
agdds_contract_test(NAME contract_inference SOURCES test_inference.cpp LIBS agdds_inference agdds_msg_convert agdds_service_clients
                    SERVICES inference_service TIMEOUT 180)

# view_selection_service: maps, H_D, entropy gradients and depth frames in, view selections out,
# bad input refused (a real small map built with common/splat).
agdds_contract_test(NAME contract_view_selection SOURCES test_view_selection.cpp
                    LIBS agdds_splat agdds_views agdds_msg_convert agdds_service_clients nlohmann_json::nlohmann_json
                    SERVICES view_selection_service TIMEOUT 300)

# The main job in small: launcher + every service + orchestrator (two short episodes), as separate processes.
agdds_contract_test(NAME contract_launcher_episode SOURCES test_launcher_episode.cpp
                    LIBS nlohmann_json::nlohmann_json SERVICES agdds_launch arm_sim_service mapping_service inference_service view_selection_service orchestrator
                    TIMEOUT 400)
# Three "hosts" (network namespaces the test creates, joined by veth links), a discovery server and
# the LAN profiles of deploy/lan: one episode across them, faults, and the same split secured (each
# host with its own identities of deploy/security/make-security.sh). Skipped without root.
agdds_contract_test(NAME contract_multi_host SOURCES test_multi_host.cpp
                    LIBS agdds_mcap nlohmann_json::nlohmann_json
                    SERVICES agdds_launch agdds_status agdds_record dds_bench arm_sim_service mapping_service inference_service
                             view_selection_service orchestrator
                    TIMEOUT 500)
target_compile_definitions(contract_multi_host PRIVATE AGDDS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# agdds_status as fresh processes against the four services: '*' and named commands, a restart, shutdown '*'.
agdds_contract_test(NAME contract_status_commands SOURCES test_status_commands.cpp
                    SERVICES agdds_status arm_sim_service mapping_service inference_service view_selection_service
                    TIMEOUT 400)

# Ctrl-C on the main job while settling and while training: reports, exit codes, no /dev/shm left.
agdds_contract_test(NAME contract_launcher_signals SOURCES test_launcher_signals.cpp
                    LIBS nlohmann_json::nlohmann_json SERVICES agdds_launch arm_sim_service mapping_service inference_service view_selection_service orchestrator
                    SERIAL TIMEOUT 400)

# restart: on-failure: a killed service restarted, the job going on, past max_restarts the job stopped.
agdds_contract_test(NAME contract_launcher_restart SOURCES test_launcher_restart.cpp
                    LIBS nlohmann_json::nlohmann_json SERVICES agdds_launch arm_sim_service mapping_service inference_service view_selection_service orchestrator
                    TIMEOUT 400)

# mapping_service fed with frames rendered by the arm_sim library (tests/contract/mapping).
add_subdirectory(mapping)

# A service killed mid-episode: that episode fails with the reason, the next one runs once it is back.
agdds_contract_test(NAME contract_episode_faults SOURCES test_episode_faults.cpp LIBS nlohmann_json::nlohmann_json
                    SERVICES arm_sim_service mapping_service inference_service orchestrator TIMEOUT 400)

# DDS Security: a secured episode with one identity per process, a participant without a
# certificate that sees nothing, grants that refuse a writer, a secured recording replayed
# (deploy/security/make-security.sh makes the CA, documents and identities; needs openssl).
agdds_contract_test(NAME contract_security SOURCES test_security.cpp LIBS agdds_mcap nlohmann_json::nlohmann_json
                    SERVICES agdds_launch arm_sim_service mapping_service inference_service view_selection_service orchestrator
                             agdds_record agdds_play agdds_status dds_bench
                    SERIAL TIMEOUT 400)
target_compile_definitions(contract_security PRIVATE AGDDS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
