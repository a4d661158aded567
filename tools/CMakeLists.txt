# The vkloco command-line program: one file per subcommand in tools/vkloco/.
file(GLOB vkloco_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vkloco/*.cpp)
# The ViSP peer of `vkloco bench track` is a library of its own (below), or a stand-in
# where CMake found no ViSP.
list(FILTER vkloco_cli_sources EXCLUDE REGEX "/bench_visp(_missing)?\\.cpp$")
if(NOT VISP_FOUND)
  list(APPEND vkloco_cli_sources ${CMAKE_CURRENT_SOURCE_DIR}/vkloco/bench_visp_missing.cpp)
endif()
add_executable(vkloco ${vkloco_cli_sources})
target_link_libraries(vkloco PRIVATE vkloco::engine CLI11::CLI11 spdlog::spdlog
                                     nlohmann_json::nlohmann_json opencv_core opencv_rgbd glfw OpenGL::GL
                                     vkloco_warnings)
target_compile_definitions(vkloco PRIVATE
  VKLOCO_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets"
  VKLOCO_DEFAULT_CALIBRATION="${PROJECT_SOURCE_DIR}/assets/calibrations/azure_kinect_wfov_2x2binned.json")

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

add_subdirectory(make_assets)
add_subdirectory(bench)
