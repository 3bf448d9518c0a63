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

# Every build-system target defined in `dir` and its sub-directories.
function(agdds_targets_below dir out)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(sub IN LISTS subdirs)
    agdds_targets_below(${sub} sub_targets)
    list(APPEND targets ${sub_targets})
  endforeach()
  set(${out} ${targets} PARENT_SCOPE)
endfunction()

# The service name of a source folder (services/<name>/...), or "" outside services/.
function(agdds_service_of dir out)
  set(name "")
  if(dir MATCHES "^${CMAKE_SOURCE_DIR}/services/([^/]+)")
    set(name ${CMAKE_MATCH_1})
  endif()
  set(${out} "${name}" PARENT_SCOPE)
endfunction()

# The layering rule (docs/architecture.md), checked when the build is configured:
#  - a service's targets link common/ libraries and their own service's, never another service's;
#  - a service's internal libraries (services/<name>/service/) export no include folder, and only
#    that service and its own tests (tests/unit/<name>) link them.
# A violation stops the configure with the offending pair.
function(agdds_check_service_layering)
  agdds_targets_below(${CMAKE_SOURCE_DIR} all_targets)
  foreach(t IN LISTS all_targets)
    get_target_property(dir ${t} SOURCE_DIR)
    agdds_service_of(${dir} own)
    get_target_property(type ${t} TYPE)
    set(deps "")
    if(NOT type STREQUAL "INTERFACE_LIBRARY")
      get_target_property(direct ${t} LINK_LIBRARIES)
      if(direct)
        list(APPEND deps ${direct})
      endif()
    endif()
    get_target_property(iface ${t} INTERFACE_LINK_LIBRARIES)
    if(iface)
      list(APPEND deps ${iface})
    endif()
    if(own AND dir MATCHES "/service$")
      get_target_property(exported ${t} INTERFACE_INCLUDE_DIRECTORIES)
      if(exported)
        message(FATAL_ERROR "layering: ${t} (services/${own}/service) exports include folders ${exported}; make them PRIVATE")
      endif()
    endif()
    foreach(dep IN LISTS deps)
      if(NOT TARGET ${dep})
        continue()
      endif()
      get_target_property(dep_dir ${dep} SOURCE_DIR)
      agdds_service_of(${dep_dir} dep_service)
      if(NOT dep_service OR dep_service STREQUAL own)
        continue()
      endif()
      if(own)
        message(FATAL_ERROR "layering: ${t} (service ${own}) links ${dep} of service ${dep_service}; "
                            "move what both need into common/")
      endif()
      if(dep_dir MATCHES "/service$" AND NOT dir MATCHES "^${CMAKE_SOURCE_DIR}/tests/unit/${dep_service}$")
        message(FATAL_ERROR "layering: ${t} links ${dep}, an internal library of service ${dep_service} "
                            "(only that service and tests/unit/${dep_service} may)")
      endif()
    endforeach()
  endforeach()
endfunction()
