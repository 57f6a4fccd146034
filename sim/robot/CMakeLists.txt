# The PR2 model: URDF to a Bullet multibody, the arm's kinematics (KDL), how the arm moves.
singulate_folder_library(singulate_sim_robot FOLDER sim/robot
  SOURCES arm_kinematics.cc manipulation_config.cc robot_model.cc robot_multibody.cc
  DEPENDS singulate_sim_geometry
  LIBS PkgConfig::BULLET PkgConfig::URDFDOM orocos-kdl)
