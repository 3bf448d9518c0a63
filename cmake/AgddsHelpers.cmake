# Small helpers shared by every CMakeLists.txt of the project.

set(AGDDS_SKIP_COMPONENTS "" CACHE STRING
    "Component folders to leave out of the build, e.g. 'splat;arm_sim' (partial builds while developing)")

# Adds every direct sub-folder of the current source dir that has a CMakeLists.txt, in name
# order, so a new component is picked up without editing its parent.
function(agdds_add_all_subdirectories)
  file(GLOB children RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
  list(SORT children)
  foreach(child IN LISTS children)
    if(child IN_LIST AGDDS_SKIP_COMPONENTS)
      message(STATUS "Skipping ${CMAKE_CURRENT_SOURCE_DIR}/${child} (AGDDS_SKIP_COMPONENTS)")
    elseif(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${child} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
      add_subdirectory(${child})
    endif()
  endforeach()
endfunction()

# agdds_unit_test(NAME name SOURCES a.cpp ... LIBS lib ... [LABELS l ...] [TIMEOUT s])
# One gtest executable registered as one ctest entry (gtest runs its cases in-process, which
# keeps ctest's bookkeeping small on a 2-core machine).
function(agdds_unit_test)
  cmake_parse_arguments(T "" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  add_test(NAME ${T_NAME} COMMAND ${T_NAME} --gtest_color=no)
  set_tests_properties(${T_NAME} PROPERTIES TIMEOUT ${T_TIMEOUT} LABELS "unit;${T_LABELS}")
endfunction()
