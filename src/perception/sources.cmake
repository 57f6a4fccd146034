# Perception (issue 4): spatial units, push evaluation, likelihood model.
target_sources(singulate_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/color.cc
  ${CMAKE_CURRENT_LIST_DIR}/dense_check.cc
  ${CMAKE_CURRENT_LIST_DIR}/likelihood_model.cc
  ${CMAKE_CURRENT_LIST_DIR}/motion_refinement.cc
  ${CMAKE_CURRENT_LIST_DIR}/overlay.cc
  ${CMAKE_CURRENT_LIST_DIR}/perception_config.cc
  ${CMAKE_CURRENT_LIST_DIR}/perception_json.cc
  ${CMAKE_CURRENT_LIST_DIR}/push_evaluation.cc
  ${CMAKE_CURRENT_LIST_DIR}/rigid_ransac.cc
  ${CMAKE_CURRENT_LIST_DIR}/roc.cc
  ${CMAKE_CURRENT_LIST_DIR}/segmentation.cc
  ${CMAKE_CURRENT_LIST_DIR}/shape_registration.cc
  ${CMAKE_CURRENT_LIST_DIR}/sparse_correspondences.cc
  ${CMAKE_CURRENT_LIST_DIR}/split_evidence.cc
  ${CMAKE_CURRENT_LIST_DIR}/surface_levels.cc
  ${CMAKE_CURRENT_LIST_DIR}/training_data.cc
  ${CMAKE_CURRENT_LIST_DIR}/unit_matching.cc
)
