# Reliability checks that run outside CI (issue 12): their figures go in the README's
# "Reliability" section; a short run of each is a ctest (tests/CMakeLists.txt).
add_executable(vkloco-map-save-kill map_save_kill.cpp)
target_link_libraries(vkloco-map-save-kill PRIVATE vkloco_slam vkloco_error Eigen3::Eigen vkloco_warnings)
