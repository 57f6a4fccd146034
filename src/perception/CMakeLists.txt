# Spatial units, push evaluation and the likelihood model.
singulate_folder_library(singulate_perception FOLDER src/perception
  SOURCES
  color.cc
  dense_check.cc
  likelihood_model.cc
  motion_refinement.cc
  overlay.cc
  perception_config.cc
  perception_json.cc
  push_evaluation.cc
  rigid_ransac.cc
  scene_state.cc
  roc.cc
  segmentation.cc
  shape_registration.cc
  sparse_correspondences.cc
  split_evidence.cc
  surface_levels.cc
  training_data.cc
  unit_matching.cc
  DEPENDS singulate_frame)
