# All dependencies are Debian packages (tools/install_deps.sh installs them).
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs video)
find_package(PCL 1.12 REQUIRED COMPONENTS common io search kdtree filters segmentation sample_consensus surface features)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(assimp REQUIRED)
find_package(orocos_kdl REQUIRED)

pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)

# PCL's exported variables, wrapped as one imported target so consumers stay explicit.
add_library(singulate_pcl INTERFACE)
target_include_directories(singulate_pcl SYSTEM INTERFACE ${PCL_INCLUDE_DIRS})
target_link_libraries(singulate_pcl INTERFACE ${PCL_LIBRARIES})
target_compile_definitions(singulate_pcl INTERFACE ${PCL_DEFINITIONS})

if(TARGET yaml-cpp::yaml-cpp)
  set(SINGULATE_YAML yaml-cpp::yaml-cpp)
else()
  set(SINGULATE_YAML yaml-cpp)
endif()
