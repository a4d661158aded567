# The vkloco command-line program: one file per subcommand in tools/vkloco/.
file(GLOB vkloco_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vkloco/*.cpp)
add_executable(vkloco ${vkloco_cli_sources})
target_link_libraries(vkloco PRIVATE vkloco::engine CLI11::CLI11 spdlog::spdlog
                                     nlohmann_json::nlohmann_json opencv_core opencv_rgbd glfw OpenGL::GL
                                     vkloco_warnings)
target_compile_definitions(vkloco PRIVATE
  VKLOCO_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets"
  VKLOCO_DEFAULT_CALIBRATION="${PROJECT_SOURCE_DIR}/assets/calibrations/azure_kinect_wfov_2x2binned.json")

add_subdirectory(make_assets)
add_subdirectory(bench)
