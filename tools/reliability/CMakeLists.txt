# Reliability checks that run outside CI (issue 12): their figures go in the README's
# "Reliability" section; a short run of each is a ctest (tests/CMakeLists.txt).
add_executable(vkloco-map-save-kill map_save_kill.cpp)
target_link_libraries(vkloco-map-save-kill PRIVATE vkloco_slam vkloco_error Eigen3::Eigen vkloco_warnings)
# The soak (issue 12, item 6): tracking and SLAM over a looping sequence for a long run;
# tools/reliability/soak.sh runs it, ctest a short run under the validation layer. Its
# samples and their summary are a library of their own, tested without a GPU.
add_library(vkloco_soak_report STATIC soak_report.cpp process_memory.cpp)
target_include_directories(vkloco_soak_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vkloco_soak_report PUBLIC nlohmann_json::nlohmann_json PRIVATE vkloco_error vkloco_warnings)
add_executable(vkloco-soak soak.cpp)
target_link_libraries(vkloco-soak PRIVATE vkloco_soak_report vkloco_track vkloco_slam vkloco_slam_input vkloco_io
                                          vkloco_mesh vkloco_gpu vkloco_files vkloco_error CLI11::CLI11 spdlog::spdlog
                                          vkloco_warnings)
