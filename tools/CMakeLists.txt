# The vkloco command-line program: one file per subcommand in tools/vkloco/.
file(GLOB vkloco_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vkloco/*.cpp)
# The ViSP peer of `vkloco bench track` is a library of its own (below), or a stand-in
# where CMake found no ViSP.
list(FILTER vkloco_cli_sources EXCLUDE REGEX "/bench_visp(_missing)?\\.cpp$")
if(NOT VISP_FOUND)
  list(APPEND vkloco_cli_sources ${CMAKE_CURRENT_SOURCE_DIR}/vkloco/bench_visp_missing.cpp)
endif()
# The SLAM's input frames (a sequence's depth and colour, registered or rectified, objects
# masked by their renders): shared by `vkloco slam`, `vkloco bench slam` and the mission loop.
add_library(vkloco_slam_input STATIC slam_input/slam_input.cpp slam_input/object_masker.cpp)
target_include_directories(vkloco_slam_input PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/slam_input/include)
target_link_libraries(vkloco_slam_input
  PUBLIC vkloco_slam vkloco_io vkloco_camera vkloco_gpu vkloco_mask opencv_core Eigen3::Eigen
  PRIVATE vkloco_render vkloco_track vkloco_mesh opencv_imgproc vkloco_warnings)
# The perception of the mission loop, frame by frame: tracker, mask at the final poses, SLAM
# in the enriched map.
add_library(vkloco_perception STATIC perception/pipeline.cpp perception/odometry_check.cpp)
target_include_directories(vkloco_perception PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/perception/include)
target_link_libraries(vkloco_perception
  PUBLIC vkloco_track vkloco_slam vkloco_camera vkloco_gpu vkloco_io vkloco_mesh opencv_core Eigen3::Eigen
  PRIVATE vkloco_slam_input vkloco_mask vkloco_render vkloco_warnings)
# Line plots as standalone SVG: the mission report's and vkloco-prof's sweeps.
add_library(vkloco_plot STATIC plot/svg_plot.cpp)
target_include_directories(vkloco_plot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/plot/include)
target_link_libraries(vkloco_plot PRIVATE vkloco_error vkloco_warnings)

# The bobbin mission (issue 10): the simulated world seen through the head camera, the loop
# that runs perception and the controller on it, and its report.
file(GLOB vkloco_mission_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mission/*.cpp)
add_library(vkloco_mission STATIC ${vkloco_mission_sources})
target_include_directories(vkloco_mission PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/mission/include)
target_link_libraries(vkloco_mission
  PUBLIC vkloco_sensor vkloco_camera vkloco_gpu vkloco_control vkloco_perception vkloco_io vkloco_slam vkloco_plot
         nlohmann_json::nlohmann_json Eigen3::Eigen
  PRIVATE vkloco_sim vkloco_top_view vkloco_mesh vkloco_files vkloco_error vkloco_warnings)
# The map seen from above, drawn with OpenCV: `vkloco slam` and, later, the enriched-map and
# mission reports.
add_library(vkloco_top_view STATIC top_view/top_view.cpp)
target_include_directories(vkloco_top_view PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/top_view/include)
target_link_libraries(vkloco_top_view PUBLIC vkloco_io vkloco_mesh Eigen3::Eigen PRIVATE vkloco_error opencv_core opencv_imgproc vkloco_warnings)

add_executable(vkloco ${vkloco_cli_sources})
target_link_libraries(vkloco PRIVATE vkloco::engine CLI11::CLI11 spdlog::spdlog
                                     nlohmann_json::nlohmann_json opencv_core opencv_rgbd opencv_imgproc opencv_imgcodecs
                                     vkloco_slam vkloco_slam_input vkloco_top_view vkloco_mission vkloco_control glfw OpenGL::GL
                                     vkloco_warnings)
# Where the program finds assets/ (tools/vkloco/assets.cpp): installed, share/vkloco beside
# its bin/; in the build tree, the source's.
file(RELATIVE_PATH vkloco_installed_assets ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR}/vkloco)
set_source_files_properties(vkloco/assets.cpp PROPERTIES COMPILE_DEFINITIONS
  "VKLOCO_SOURCE_ASSETS_DIR=\"${PROJECT_SOURCE_DIR}/assets\";VKLOCO_INSTALLED_ASSETS_FROM_BIN=\"${vkloco_installed_assets}\"")

if(VISP_FOUND)
  # C++17: ViSP 3.5's headers do not compile as C++20 (constructors named as template-ids).
  # They warn under our flags (-Wconversion in vpMbtTukeyEstimator.h): system headers, as
  # Debian's already are in the compiler's multiarch folder.
  add_library(vkloco_bench_visp STATIC vkloco/bench_visp.cpp)
  set_target_properties(vkloco_bench_visp PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
  target_include_directories(vkloco_bench_visp SYSTEM PRIVATE ${VISP_INCLUDE_DIRS})
  target_link_libraries(vkloco_bench_visp PRIVATE vkloco_files Eigen3::Eigen visp_mbt visp_core vkloco_warnings)
  target_link_libraries(vkloco PRIVATE vkloco_bench_visp)
endif()

# vkloco-prof (issue 11): the per-frame pipeline profiled region by region. Its reports,
# traces and comparisons are a library of their own, pure logic tested in tests/prof.
add_library(vkloco_prof_report STATIC prof/report.cpp prof/trace.cpp prof/compare.cpp prof/sweep_summary.cpp)
target_include_directories(vkloco_prof_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/prof/include)
target_link_libraries(vkloco_prof_report PUBLIC vkloco_gpu vkloco_plot nlohmann_json::nlohmann_json
                                          PRIVATE vkloco_error vkloco_warnings)
add_executable(vkloco-prof prof/main.cpp prof/run_command.cpp prof/compare_command.cpp prof/profiled_input.cpp
                           prof/profiled_pipeline.cpp prof/sweep_points.cpp vkloco/assets.cpp)
target_link_libraries(vkloco-prof PRIVATE vkloco_prof_report vkloco::engine CLI11::CLI11 spdlog::spdlog
                                          nlohmann_json::nlohmann_json vkloco_warnings)

add_subdirectory(make_assets)
add_subdirectory(bench)
add_subdirectory(reliability)
