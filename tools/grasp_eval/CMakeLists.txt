# Evaluation and pictures of the grasp model (docs/grasp_model.md, Evaluation):
# agdds_eval_grasp_model (Table 5 figures on held-out dataset scenes) and agdds_grasp_pictures
# (sampled grasps drawn as grippers coloured by p_S), on common/grasp_eval (metrics and drawing).
add_executable(agdds_eval_grasp_model agdds_eval_grasp_model.cpp)
target_link_libraries(agdds_eval_grasp_model PRIVATE agdds_grasp_eval agdds_grasp_dataset_scene agdds_inference agdds_cli)

add_executable(agdds_grasp_pictures agdds_grasp_pictures.cpp)
target_link_libraries(agdds_grasp_pictures PRIVATE agdds_grasp_eval agdds_grasp_dataset_scene agdds_inference agdds_splat agdds_cli)
