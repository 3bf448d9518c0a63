# services/orchestrator: the choice of the grasps sent to arm_sim.
agdds_unit_test(NAME test_orchestrator SOURCES test_grasps_to_execute.cpp LIBS agdds_orchestrator)
target_include_directories(test_orchestrator PRIVATE ${PROJECT_SOURCE_DIR}/services/orchestrator)
