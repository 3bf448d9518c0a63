# Evaluation and pictures of the grasp model (docs/grasp_model.md, Evaluation):
# agdds_eval_grasp_model (Table 5 figures on held-out dataset scenes) and agdds_grasp_pictures
# (sampled grasps drawn as grippers coloured by p_S), on common/grasp_eval (metrics and drawing).
add_executable(agdds_eval_grasp_model agdds_eval_grasp_model.cpp)
target_link_libraries(agdds_eval_grasp_model PRIVATE agdds_grasp_eval agdds_grasp_dataset_scene agdds_inference agdds_cli)

add_executable(agdds_grasp_pictures agdds_grasp_pictures.cpp)
target_link_libraries(agdds_grasp_pictures PRIVATE agdds_grasp_eval agdds_grasp_dataset_scene agdds_inference agdds_splat agdds_cli)

# How far the dataset's labels hold under small perturbations of the grasp (docs/grasp_model.md,
# "How sharp the labels are"): the AP a model at that resolution could reach.
add_executable(agdds_label_resolution agdds_label_resolution.cpp)
target_link_libraries(agdds_label_resolution PRIVATE agdds_grasp_eval agdds_grasp_dataset_scene agdds_splat agdds_cli)
