# Benchmarks (not tests): Google Benchmark programs that print machine-readable figures.
find_package(benchmark REQUIRED)

add_executable(vkloco-bench-render render_benchmark.cpp)
target_link_libraries(vkloco-bench-render PRIVATE vkloco_render vkloco_mesh vkloco_camera vkloco_gpu
                                                  benchmark::benchmark vkloco_warnings)
target_compile_definitions(vkloco-bench-render PRIVATE VKLOCO_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")

add_executable(vkloco-bench-mapfile map_file_benchmark.cpp)
target_link_libraries(vkloco-bench-mapfile PRIVATE vkloco_slam SQLite::SQLite3 benchmark::benchmark vkloco_warnings)
