# Perception tests: one file per source file in src/perception.
singulate_test(test_perception
  perception/synthetic_scene.cc
  perception/color_test.cc
  perception/dense_check_test.cc
  perception/likelihood_model_test.cc
  perception/motion_refinement_test.cc
  perception/perception_config_test.cc
  perception/perception_json_test.cc
  perception/overlay_test.cc
  perception/push_evaluation_test.cc
  perception/rigid_ransac_test.cc
  perception/scene_state_test.cc
  perception/roc_test.cc
  perception/segmentation_test.cc
  perception/shape_registration_test.cc
  perception/sparse_correspondences_test.cc
  perception/split_evidence_test.cc
  perception/surface_levels_test.cc
  perception/training_data_test.cc
  perception/unit_matching_test.cc
  LIBS singulate_core)
