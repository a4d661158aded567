# vkloco-make-assets: writes the procedural CAD models committed in assets/models.
file(GLOB make_assets_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(vkloco-make-assets ${make_assets_sources})
target_link_libraries(vkloco-make-assets PRIVATE vkloco_mesh CLI11::CLI11 vkloco_warnings)
