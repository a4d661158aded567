cmake_minimum_required(VERSION 3.25)
project(vkloco VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(VKLOCO_BUILD_TESTS "Build the GoogleTest suite" ON)
option(VKLOCO_VALIDATION_DEFAULT "Enable the Khronos validation layer unless VKLOCO_VALIDATION=0" OFF)
option(VKLOCO_WERROR "Treat compiler warnings as errors" OFF)
# The fuzz preset: fuzz/'s targets link with libFuzzer (clang) instead of their replay main.
option(VKLOCO_FUZZ "Build the fuzz targets as libFuzzer binaries (clang, the fuzz preset)" OFF)
# Public data the SLAM tests and benchmarks measure against (ICL-NUIM's micro cut), kept
# beside the repository, not in it; tests that need it skip, saying so, where it is absent.
set(VKLOCO_SHARED_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder holding icl_livingroom1_micro/ (public data the SLAM tests use)")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(VklocoWarnings)
include(VklocoShaders)

find_package(Vulkan 1.3 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(draco REQUIRED)
find_package(PNG REQUIRED)
find_package(OpenCV 4.6 REQUIRED COMPONENTS core rgbd features2d calib3d flann imgproc imgcodecs)
# The SLAM's optimizations and its map file.
find_package(Ceres 2.1 REQUIRED)
find_package(SQLite3 3.40 REQUIRED)
# The enriched map's point clouds: voxel grids, normals, plane fits, registration.
# Open3D's package accepts only its exact version: the minimum is checked here instead.
find_package(Open3D REQUIRED)
if(Open3D_VERSION VERSION_LESS 0.16)
  message(FATAL_ERROR "vkloco needs Open3D 0.16 or newer (Debian: libopen3d-dev), found ${Open3D_VERSION}")
endif()
# Optional: ViSP's dense depth tracker, the same-problem peer of `vkloco bench track`
# (Debian: libvisp-dev; -DCMAKE_DISABLE_FIND_PACKAGE_VISP=ON builds without it). ViSP's
# package configuration sets CMAKE_CXX_STANDARD to 17 and appends -fopenmp -fPIC to
# CMAKE_CXX_FLAGS for whoever finds it; found inside a function, that stays there.
function(vkloco_find_visp)
  find_package(VISP 3.5 QUIET)
  set(VISP_FOUND ${VISP_FOUND} PARENT_SCOPE)
  set(VISP_VERSION ${VISP_VERSION} PARENT_SCOPE)
  set(VISP_INCLUDE_DIRS ${VISP_INCLUDE_DIRS} PARENT_SCOPE)
endfunction()
vkloco_find_visp()
if(VISP_FOUND)
  message(STATUS "ViSP ${VISP_VERSION}: vkloco bench track compares with its dense depth tracker")
else()
  message(STATUS "ViSP not found: vkloco bench track will skip its ViSP peer")
endif()
find_package(glfw3 3.3 REQUIRED)
find_package(OpenGL REQUIRED)
find_program(GLSLC glslc REQUIRED)
find_program(SPIRV_DIS spirv-dis REQUIRED)

add_subdirectory(shaders)
add_subdirectory(engine)
add_subdirectory(slam)
add_subdirectory(control)
add_subdirectory(tools)
include(VklocoInstall)

if(VKLOCO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(fuzz)
endif()
