# Benchmarks (not tests): Google Benchmark programs that print machine-readable figures.
find_package(benchmark REQUIRED)

add_executable(vkloco-bench-render render_benchmark.cpp)
target_link_libraries(vkloco-bench-render PRIVATE vkloco_render vkloco_mesh vkloco_camera vkloco_gpu
                                                  benchmark::benchmark vkloco_warnings)
target_compile_definitions(vkloco-bench-render PRIVATE VKLOCO_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")

add_executable(vkloco-bench-mapfile map_file_benchmark.cpp)
target_link_libraries(vkloco-bench-mapfile PRIVATE vkloco_slam SQLite::SQLite3 benchmark::benchmark vkloco_warnings)

# Place recognition: the library's vocabulary tree against FLANN LSH voting on ICL-NUIM.
add_executable(vkloco-bench-place place_recognition_benchmark.cpp)
target_link_libraries(vkloco-bench-place PRIVATE vkloco_slam vkloco_io nlohmann_json::nlohmann_json opencv_core
                                                 opencv_features2d opencv_flann opencv_imgproc
                                                 opencv_imgcodecs vkloco_warnings)
target_compile_definitions(vkloco-bench-place PRIVATE
  VKLOCO_ICL_DIR="${VKLOCO_SHARED_DATA_DIR}/icl_livingroom1_micro")

# Relocalization in a 1000-keyframe map of ICL-NUIM copies.
add_executable(vkloco-bench-slam-relocalization slam_relocalization.cpp)
target_link_libraries(vkloco-bench-slam-relocalization PRIVATE vkloco_slam opencv_imgcodecs opencv_imgproc vkloco_warnings)

# The SLAM input's mask, depth rectification and colour undistortion: CPU references
# against their GPU kernels.
add_executable(vkloco-bench-mask mask_benchmark.cpp)
target_link_libraries(vkloco-bench-mask PRIVATE vkloco_mask vkloco_camera vkloco_gpu benchmark::benchmark vkloco_warnings)
target_compile_definitions(vkloco-bench-mask PRIVATE VKLOCO_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")

# The mask at the tracked objects' final poses from the tracker's own id render against a
# second render, and how often the first applies while the bobbin is rolled.
add_executable(vkloco-bench-mask-reuse mask_reuse_benchmark.cpp)
target_link_libraries(vkloco-bench-mask-reuse PRIVATE vkloco_track vkloco_sensor vkloco_mask vkloco_render vkloco_camera
                                                      vkloco_gpu benchmark::benchmark vkloco_warnings)
target_compile_definitions(vkloco-bench-mask-reuse PRIVATE VKLOCO_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
