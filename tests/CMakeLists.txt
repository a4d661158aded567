# One GoogleTest binary per engine folder, tests/<folder>/*.cpp. GPU suites run on
# lavapipe with the Khronos validation layer on (see tests/support/gpu_fixture.hpp).
find_package(GTest REQUIRED)
include(GoogleTest)

set(VKLOCO_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(VKLOCO_ASSETS_DIR ${PROJECT_SOURCE_DIR}/assets)

function(vkloco_test_suite name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  add_executable(vkloco_${name}_tests ${sources})
  target_include_directories(vkloco_${name}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(vkloco_${name}_tests PRIVATE
    VKLOCO_TEST_DATA_DIR="${VKLOCO_TEST_DATA_DIR}"
    VKLOCO_ASSETS_DIR="${VKLOCO_ASSETS_DIR}")
  target_link_libraries(vkloco_${name}_tests PRIVATE ${ARG_LIBS} vkloco_warnings GTest::gtest_main GTest::gmock)
  gtest_discover_tests(vkloco_${name}_tests
    DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "VKLOCO_VALIDATION=1;LP_NUM_THREADS=2")
endfunction()

vkloco_test_suite(gpu LIBS vkloco_gpu vkloco_camera)
vkloco_test_suite(render LIBS vkloco_render vkloco_mesh)
vkloco_test_suite(track LIBS vkloco_track vkloco_sensor vkloco_mask)
# The tracker's internals (engine/track/*.hpp: pyramids, ICP steps and their CPU
# references), which the tests hold the GPU kernels to; the API is vkloco/track/tracker.hpp.
target_include_directories(vkloco_track_tests PRIVATE ${PROJECT_SOURCE_DIR}/engine)
vkloco_test_suite(camera LIBS vkloco_camera)
vkloco_test_suite(mesh LIBS vkloco_mesh)
vkloco_test_suite(io LIBS vkloco_io)
vkloco_test_suite(sensor LIBS vkloco_sensor)
vkloco_test_suite(eval LIBS vkloco_eval)
vkloco_test_suite(mask LIBS vkloco_mask)
vkloco_test_suite(slam LIBS vkloco_slam vkloco_io vkloco_eval SQLite::SQLite3 opencv_core
                             opencv_features2d opencv_imgproc opencv_imgcodecs
                             vkloco_render vkloco_sensor vkloco_mesh)
# The SLAM and its place recognition are tested on public data that the repository does not
# carry: ICL-NUIM next to it, in ../shared/data (those tests skip when it is absent).
# The SLAM's internal parts (its feature extractor) are tested through its own headers.
# Machine registration is tested on map clouds ray cast on the CPU (vkloco_render) with
# the sensor's depth noise (vkloco_sensor).
target_include_directories(vkloco_slam_tests PRIVATE ${PROJECT_SOURCE_DIR}/slam)
target_compile_definitions(vkloco_slam_tests PRIVATE
  VKLOCO_SHARED_DATA_DIR="${VKLOCO_SHARED_DATA_DIR}"
  VKLOCO_ICL_DIR="${VKLOCO_SHARED_DATA_DIR}/icl_livingroom1_micro")
vkloco_test_suite(control LIBS vkloco_control)
vkloco_test_suite(sim LIBS vkloco_sim)
vkloco_test_suite(mission LIBS vkloco_mission vkloco_camera nlohmann_json::nlohmann_json)
# vkloco-prof's reports, traces and comparisons (tools/prof), without a GPU.
vkloco_test_suite(prof LIBS vkloco_prof_report)
# The tools' libraries: the SLAM's input frames and object masks, the top view.
vkloco_test_suite(tools LIBS vkloco_slam_input vkloco_top_view vkloco_perception vkloco_sensor)
# The soak's samples and summary (tools/reliability), without a GPU.
vkloco_test_suite(reliability LIBS vkloco_soak_report vkloco_error)
add_subdirectory(cli)
add_subdirectory(install)
# Interrupted map saves (issue 12, item 5): a short run of tools/reliability's kill loop,
# whose 200-save run is tools/reliability/map_save_kill.sh.
add_test(NAME reliability.MapSaveKill
         COMMAND vkloco-map-save-kill --saves 8 --keyframes 20 --features 300 --cloud-points 50000 --seed 3
                 --folder ${CMAKE_CURRENT_BINARY_DIR}/map_save_kill)
set_tests_properties(reliability.MapSaveKill PROPERTIES LABELS reliability TIMEOUT 60)
