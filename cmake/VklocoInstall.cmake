# `cmake --install <build> --prefix P`: the vkloco and vkloco-prof programs in P/bin, its assets in
# P/share/vkloco, the libraries vkloco::engine, vkloco::slam and vkloco::control (static, as
# the build makes them) in P/lib, their public headers in P/include and a CMake package
# (P/lib/cmake/vkloco) with which a consumer's find_package(vkloco CONFIG) links them.
include(CMakePackageConfigHelpers)

# Developer programs are not installed: vkloco-make-assets rewrites the committed models and
# the vkloco-bench-* benchmarks read the source tree and ../shared/data.
install(TARGETS vkloco vkloco-prof RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/assets/ DESTINATION ${CMAKE_INSTALL_DATADIR}/vkloco)

# Each library with every library it links: static archives carry no dependencies of their
# own, so a consumer links the engine's folders, the embedded shaders and the header-only
# targets too. They are named without the vkloco_ prefix under the vkloco:: namespace
# (vkloco_engine is vkloco::engine), as the build tree's aliases are.
set(vkloco_installed_libraries
  vkloco_error vkloco_shader_layouts vkloco_shaders vkloco_files vkloco_camera vkloco_gpu vkloco_mesh
  vkloco_render vkloco_track vkloco_io vkloco_eval vkloco_sensor vkloco_mask vkloco_engine
  vkloco_slam vkloco_control)
foreach(library IN LISTS vkloco_installed_libraries)
  string(REGEX REPLACE "^vkloco_" "" export_name ${library})
  set_target_properties(${library} PROPERTIES EXPORT_NAME ${export_name})
endforeach()
install(TARGETS ${vkloco_installed_libraries} EXPORT vkloco-targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/engine/include/ ${PROJECT_SOURCE_DIR}/slam/include/
                  ${PROJECT_SOURCE_DIR}/control/include/
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The layouts GLSL and C++ share (camera_params.h, ...), which engine's public headers include.
file(GLOB vkloco_shader_layout_headers ${PROJECT_SOURCE_DIR}/shaders/include/*.h)
install(FILES ${vkloco_shader_layout_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/vkloco/shader_layouts)

set(vkloco_package_dir ${CMAKE_INSTALL_LIBDIR}/cmake/vkloco)
install(EXPORT vkloco-targets NAMESPACE vkloco:: DESTINATION ${vkloco_package_dir})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/vklocoConfig.cmake.in
  ${PROJECT_BINARY_DIR}/vklocoConfig.cmake INSTALL_DESTINATION ${vkloco_package_dir})
# 0.x: a minor version may change the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/vklocoConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/vklocoConfig.cmake ${PROJECT_BINARY_DIR}/vklocoConfigVersion.cmake
        DESTINATION ${vkloco_package_dir})
