# The inference service: the DDS adapter around GraspInference, and the main.
add_library(agdds_inference_dds inference_adapter.cpp)
target_include_directories(agdds_inference_dds PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(agdds_inference_dds PUBLIC agdds_inference agdds_dds agdds_msg_convert
                                          PRIVATE nlohmann_json::nlohmann_json)

add_executable(inference_service inference_main.cpp)
target_link_libraries(inference_service PRIVATE agdds_inference_dds)
target_compile_definitions(inference_service PRIVATE AGDDS_INFERENCE_MODELS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../models")
