# The DDS layer every binary uses: participants from our XML profiles, typed readers/writers,
# request/reply, service status and lifecycle, and the service kit (ServiceRuntime) every service is built on.

# The default participant profile and the QoS classes are compiled into every binary (from the one
# copy of each in deploy/profiles), so a binary copied elsewhere still stays on loopback.
set(loopback_xml ${AGDDS_DEPLOY_DIR}/profiles/loopback.xml)
set(qos_xml ${AGDDS_DEPLOY_DIR}/profiles/qos.xml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${loopback_xml} ${qos_xml})
file(READ ${loopback_xml} AGDDS_LOOPBACK_PROFILE_XML)
file(READ ${qos_xml} AGDDS_QOS_PROFILE_XML)
configure_file(src/embedded_profile.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_profile.cpp @ONLY)

add_library(agdds_dds
  src/profile.cpp
  src/node.cpp
  src/time.cpp
  src/shutdown.cpp
  src/status_publisher.cpp
  src/service_runtime.cpp
  src/serial_executor.cpp
  src/cli.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/embedded_profile.cpp)
target_include_directories(agdds_dds PUBLIC include)
target_link_libraries(agdds_dds PUBLIC agdds_msgs agdds_expected fastrtps fastcdr spdlog::spdlog Threads::Threads agdds_cli
                                nlohmann_json::nlohmann_json)
target_compile_definitions(agdds_dds PRIVATE AGDDS_DEPLOY_DIR="${AGDDS_DEPLOY_DIR}")
