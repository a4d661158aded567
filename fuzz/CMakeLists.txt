# Fuzz targets, one per reader (fuzz/README.md). Each <name>.cpp defines
# LLVMFuzzerTestOneInput. In the fuzz preset (VKLOCO_FUZZ, clang) it links with libFuzzer
# and runs from tools/fuzz/run.sh; in every other build it links with replay_main.cpp and
# runs once over its seed corpus and its regressions as the ctest test fuzz.<name> (label
# `fuzz`), so that a crash once found stays fixed.
add_custom_target(vkloco_fuzz_targets)
# Compiled once for all targets.
add_library(vkloco_fuzz_support OBJECT fuzz_support.cpp)
target_link_libraries(vkloco_fuzz_support PUBLIC vkloco_error PRIVATE vkloco_warnings)
if(NOT VKLOCO_FUZZ)
  add_library(vkloco_fuzz_replay_main OBJECT replay_main.cpp)
  target_link_libraries(vkloco_fuzz_replay_main PRIVATE vkloco_warnings)
endif()

function(vkloco_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "LIBS;SOURCES" ${ARGN})
  set(target vkloco_fuzz_${name})
  add_executable(${target} ${name}.cpp ${ARG_SOURCES})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE vkloco_fuzz_support vkloco_warnings ${ARG_LIBS})
  if(VKLOCO_FUZZ)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    target_link_libraries(${target} PRIVATE vkloco_fuzz_replay_main)
    add_test(NAME fuzz.${name}
             COMMAND ${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
                     ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 120)
  endif()
  add_dependencies(vkloco_fuzz_targets ${target})
endfunction()

foreach(format gltf glb obj ply)
  vkloco_fuzz_target(${format} LIBS vkloco_mesh)
endforeach()
vkloco_fuzz_target(calibration LIBS vkloco_camera)
vkloco_fuzz_target(azure_kinect LIBS vkloco_camera)
vkloco_fuzz_target(sequence LIBS vkloco_io)
vkloco_fuzz_target(depth_png LIBS vkloco_io)
vkloco_fuzz_target(color_png LIBS vkloco_io)
vkloco_fuzz_target(trajectory LIBS vkloco_io)
vkloco_fuzz_target(imu LIBS vkloco_io)
# The map file's reader and the map's plain types only: vkloco_slam would bring OpenCV,
# Ceres and Open3D into the fuzz build, none of which the map file touches.
vkloco_fuzz_target(map
  SOURCES ${PROJECT_SOURCE_DIR}/slam/map_file.cpp ${PROJECT_SOURCE_DIR}/slam/map.cpp
  LIBS vkloco_camera vkloco_files SQLite::SQLite3 Eigen3::Eigen)
target_include_directories(vkloco_fuzz_map PRIVATE ${PROJECT_SOURCE_DIR}/slam/include)
vkloco_fuzz_target(mission LIBS vkloco_control)
vkloco_fuzz_target(profile LIBS vkloco_control)
