# Speed benchmark of the grasp model on 2 cores (randomly initialised model, synthetic points):
# forward + pose gradient per grasp, Langevin sampling, the entropy gradient, growth with N.
# Prints markdown.
add_executable(grasp_model_bench grasp_model_bench.cpp)
target_link_libraries(grasp_model_bench PRIVATE agdds_inference agdds_cli)
