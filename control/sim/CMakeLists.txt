# vkloco::sim: the simulated world the controller drives (issue 10): the bobbin, the
# unwinder and the lab on MuJoCo, the robot kinematic. MuJoCo stays private: no MuJoCo type
# appears in a public header.
find_package(mujoco 2.2 REQUIRED)
# Debian 12's libmujoco-dev 2.2.2 names /usr/include/libqhull_r/ among its include
# directories without depending on libqhull-dev; MuJoCo's public headers never include
# qhull, so a directory that is not there is dropped rather than failing the configure.
get_target_property(vkloco_mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
set(vkloco_mujoco_existing_includes)
foreach(dir IN LISTS vkloco_mujoco_includes)
  if(EXISTS "${dir}")
    list(APPEND vkloco_mujoco_existing_includes "${dir}")
  endif()
endforeach()
set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${vkloco_mujoco_existing_includes}")
file(GLOB vkloco_sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vkloco_sim STATIC ${vkloco_sim_sources})
target_include_directories(vkloco_sim
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vkloco_sim
  PUBLIC vkloco_control
  PRIVATE vkloco_warnings mujoco::mujoco)
add_library(vkloco::sim ALIAS vkloco_sim)
