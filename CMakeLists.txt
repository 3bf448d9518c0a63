cmake_minimum_required(VERSION 3.22)
project(activegrasp_dds VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the services are compute-bound (splatting, physics, Langevin sampling).
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Every executable lands in <build>/bin, so the launcher and scripts find services in one place.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# Warnings for our own code; generated and third-party code is compiled without -Werror.
add_compile_options(-Wall -Wextra -Wpedantic -Wno-unused-parameter)

# ccache when the machine has it (developer machines; CI builds without it).
find_program(AGDDS_CCACHE ccache)
if(AGDDS_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${AGDDS_CCACHE})
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(AgddsHelpers)

find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(GTest REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(yaml-cpp REQUIRED)

enable_testing()

# Where every binary finds the shipped deploy/ files when it runs from the build tree.
set(AGDDS_DEPLOY_DIR ${CMAKE_CURRENT_SOURCE_DIR}/deploy)

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(services)
add_subdirectory(tools)
add_subdirectory(tests)

# Services link common/ and themselves only (cmake/AgddsHelpers.cmake): a violation stops here.
agdds_check_service_layering()
