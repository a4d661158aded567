# A program outside the vkloco tree that builds against an installed vkloco, as a robot's
# own software would: only find_package(vkloco) and the vkloco:: targets.
cmake_minimum_required(VERSION 3.25)
project(vkloco_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(vkloco 0.1 CONFIG REQUIRED)
add_executable(vkloco_consumer main.cpp)
target_link_libraries(vkloco_consumer PRIVATE vkloco::engine vkloco::slam vkloco::control)

# A file including every installed header (check_install.cmake writes it): each must compile
# with only what the three targets bring.
if(VKLOCO_ALL_HEADERS_SOURCE)
  add_library(vkloco_all_headers OBJECT ${VKLOCO_ALL_HEADERS_SOURCE})
  target_link_libraries(vkloco_all_headers PRIVATE vkloco::engine vkloco::slam vkloco::control)
endif()
