# vkloco::slam: the CPU keyframe RGB-D SLAM and its maps (DESIGN.md, "SLAM"). No Vulkan:
# OpenCV for ORB, PnP and FLANN, Ceres for the optimizations, SQLite for the map file.
# enrich/: the enriched map's offline layers (dense cloud, ground plane, machines,
# waypoints), with Open3D for the point-cloud work. OpenMP: to set the thread count of
# Open3D's parallel loops (enrich/machine_registration.cpp).
find_package(OpenMP REQUIRED COMPONENTS CXX)
file(GLOB vkloco_slam_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/enrich/*.cpp)
add_library(vkloco_slam STATIC ${vkloco_slam_sources})
target_include_directories(vkloco_slam
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# OpenCV's core is public: vkloco/slam/slam.hpp takes frames as cv::Mat.
target_link_libraries(vkloco_slam
  PUBLIC vkloco_camera vkloco_mesh Eigen3::Eigen opencv_core
  PRIVATE $<BUILD_INTERFACE:vkloco_warnings> vkloco_files opencv_features2d opencv_calib3d
          opencv_flann opencv_imgproc Ceres::ceres SQLite::SQLite3 Open3D::Open3D
          nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
add_library(vkloco::slam ALIAS vkloco_slam)
