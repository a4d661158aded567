# vkloco::control: the loco-manipulation controller (DESIGN.md, "Controller"): the FSM, the
# actions, footstep and grasp planning, robot profiles and missions. No Vulkan, no OpenCV, no
# physics engine: it talks to perception through Estimates and to the world through
# Commands (vkloco/control/interfaces.hpp).
file(GLOB vkloco_control_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/fsm/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/plan/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/actions/*.cpp)
add_library(vkloco_control STATIC ${vkloco_control_sources})
target_include_directories(vkloco_control
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vkloco_control
  PUBLIC vkloco_error Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE $<BUILD_INTERFACE:vkloco_warnings> vkloco_files)
add_library(vkloco::control ALIAS vkloco_control)

add_subdirectory(sim)
