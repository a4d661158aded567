# GLSL sources of every GPU stage. shaders/include holds what GLSL and C++ share: the
# layout headers (*.h, included by both) and GLSL libraries such as camera.glsl.
add_library(vkloco_shader_layouts INTERFACE)
# Installed in include/vkloco/shader_layouts: engine's public headers include them by name.
target_include_directories(vkloco_shader_layouts INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/vkloco/shader_layouts>)

vkloco_add_shaders(vkloco_shaders SOURCES
  gpu/reduce_sum_partials.comp
  gpu/reduce_sum_final.comp
  gpu/self_check_triangle.vert
  gpu/self_check_triangle.frag
  camera/project_points.comp
  render/depth.vert
  render/depth_clipped.vert
  render/depth_clipped.geom
  render/depth.frag
  sensor/color.vert
  sensor/color_clipped.vert
  sensor/color_clipped.geom
  sensor/color.frag
  track/downsample_depth.comp
  track/vertex_normal.comp
  track/icp_residuals.comp
  track/icp_scale.comp
  track/icp_associate.comp
  track/icp_reduce.comp
  track/icp_solve_f64.comp
  track/icp_solve_f32.comp
  track/compact_model_points.comp
  track/select_object_depth.comp
  mask/object_mask_rows.comp
  mask/object_mask_disc.comp
  mask/rectify_splat.comp
  mask/rectify_resolve.comp
  mask/rectify_fill_evaluate.comp
  mask/rectify_fill_apply.comp
  mask/undistort_color.comp
)
