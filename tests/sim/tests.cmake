# Simulator tests (sim/). The pile test settles 20 seeds of every shipped scenario.
singulate_test(test_sim_robot sim/robot/arm_kinematics_test.cc sim/robot/robot_model_test.cc sim/robot/robot_multibody_test.cc LIBS singulate_sim)
singulate_test(test_sim_manipulation sim/pr2/simulated_pr2_test.cc LIBS singulate_sim)
singulate_test(test_sim_assets sim/geometry/mesh_test.cc sim/objects/item_type_test.cc sim/scenario/scenario_test.cc LIBS singulate_sim)
singulate_test(test_sim_world sim/world/world_test.cc sim/world/scene_test.cc sim/world/scene_camera_test.cc LIBS singulate_sim)
singulate_test(test_sim_perception sim/perception/stationarity_on_render_test.cc LIBS singulate_sim)
# Grasp trials: the grasp planner on rendered frames and the simulated grasp, against ground
# truth, per shipped item type (one test per type and layout, so ctest runs them in parallel).
singulate_test(test_sim_grasp sim/pr2/grasp_trial_test.cc LIBS singulate_sim)
