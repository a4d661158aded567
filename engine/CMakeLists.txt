# vkloco::engine: GPU runtime and perception kernels. Each folder is its own static
# library so that a folder's dependencies stay visible (only gpu links Vulkan).
add_library(vkloco_error INTERFACE)
# Include folders are the source's in the build tree and the prefix's include/ once
# installed (cmake/VklocoInstall.cmake); vkloco_warnings is the build's own, never a consumer's.
target_include_directories(vkloco_error INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

function(vkloco_engine_module name)
  cmake_parse_arguments(ARG "" "" "PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  add_library(vkloco_${name} STATIC ${sources})
  target_include_directories(vkloco_${name}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/${name})
  target_link_libraries(vkloco_${name} PUBLIC vkloco_error ${ARG_PUBLIC_DEPS}
                                       PRIVATE $<BUILD_INTERFACE:vkloco_warnings> ${ARG_PRIVATE_DEPS})
endfunction()

vkloco_engine_module(files)
vkloco_engine_module(camera
  PUBLIC_DEPS Eigen3::Eigen vkloco_shader_layouts
  PRIVATE_DEPS vkloco_files nlohmann_json::nlohmann_json)
vkloco_engine_module(gpu
  PUBLIC_DEPS
  PRIVATE_DEPS Vulkan::Vulkan vkloco_shaders spdlog::spdlog)
target_compile_definitions(vkloco_gpu PRIVATE
  VULKAN_HPP_NO_CONSTRUCTORS
  VKLOCO_VALIDATION_DEFAULT=$<BOOL:${VKLOCO_VALIDATION_DEFAULT}>)
vkloco_engine_module(mesh PUBLIC_DEPS Eigen3::Eigen PRIVATE_DEPS vkloco_files TinyGLTF::TinyGLTF draco::draco PNG::PNG nlohmann_json::nlohmann_json)

vkloco_engine_module(render
  PUBLIC_DEPS vkloco_camera vkloco_gpu Eigen3::Eigen
  PRIVATE_DEPS vkloco_mesh vkloco_shader_layouts)

vkloco_engine_module(track
  PUBLIC_DEPS vkloco_render vkloco_mesh vkloco_camera vkloco_gpu Eigen3::Eigen
  PRIVATE_DEPS vkloco_shader_layouts)

vkloco_engine_module(io PUBLIC_DEPS vkloco_camera vkloco_files Eigen3::Eigen PRIVATE_DEPS PNG::PNG)
# Trajectory metrics (TUM RGB-D's ATE and RPE) on poses read by io.
vkloco_engine_module(eval PUBLIC_DEPS vkloco_io Eigen3::Eigen)
vkloco_engine_module(sensor
  PUBLIC_DEPS vkloco_render vkloco_mesh vkloco_camera vkloco_gpu vkloco_io Eigen3::Eigen
  PRIVATE_DEPS vkloco_shader_layouts)

# The object mask and the masked depth and colour in an undistorted colour pinhole, the
# SLAM's input (DESIGN.md, tracker step 7).
# The GPU kernels of the same math (gpu_*.cpp) sit beside their CPU references.
vkloco_engine_module(mask
  PUBLIC_DEPS vkloco_camera vkloco_io vkloco_gpu Eigen3::Eigen
  PRIVATE_DEPS vkloco_shader_layouts)

add_library(vkloco_engine INTERFACE)
target_link_libraries(vkloco_engine INTERFACE vkloco_files vkloco_camera vkloco_gpu vkloco_render vkloco_track vkloco_mesh vkloco_io vkloco_eval vkloco_sensor vkloco_mask)
add_library(vkloco::engine ALIAS vkloco_engine)
