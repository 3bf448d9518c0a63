agdds_unit_test(NAME test_dds
  SOURCES test_profile.cpp test_topics.cpp test_serial_executor.cpp test_request_reply.cpp test_child_process.cpp
          test_latest_input_worker.cpp test_expected.cpp test_service_kit.cpp test_episode_tracker.cpp
          test_hold_queue.cpp
  LIBS agdds_dds agdds_process
  LABELS dds)
target_compile_definitions(test_dds PRIVATE AGDDS_IDL_DIR="${AGDDS_IDL_SOURCE_DIR}" AGDDS_DEPLOY_DIR="${AGDDS_DEPLOY_DIR}"
                                   AGDDS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# Its participants use a domain of their own (in-process endpoints, no other process involved):
# kMaxDomainId, which DomainLease never hands out.
set_tests_properties(test_dds PROPERTIES ENVIRONMENT "AGDDS_DOMAIN_ID=231")
