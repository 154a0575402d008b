cmake_minimum_required(VERSION 3.20)
project(lightcuts LANGUAGES CXX VERSION 0.1.0)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LC_WARNINGS_AS_ERRORS "Treat compiler warnings as errors (CI)" OFF)
option(LC_BUILD_TESTS "Build the GoogleTest suite" ON)
option(LC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LC_FUZZ "Build the libFuzzer targets (clang only)" OFF)

# --- Dependencies: Debian 12 packages only (scripts/setup-deps installs them). ---
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(CGAL REQUIRED)
find_package(ZLIB REQUIRED)
# OpenImageIO's CMake config names a missing /usr/include/opencv4 on Debian 12: use pkg-config.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
pkg_check_modules(OCIO REQUIRED IMPORTED_TARGET OpenColorIO)
# OpenVDB ships its find module (and its FindTBB, FindBlosc...) in its own folder; NanoVDB is header-only.
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB /usr/lib/cmake/OpenVDB)
find_package(OpenVDB REQUIRED)
find_path(NANOVDB_INCLUDE_DIR nanovdb/NanoVDB.h REQUIRED)

# Flags shared by every project target (kept off third-party code).
add_library(lc_options INTERFACE)
target_compile_options(lc_options INTERFACE -Wall -Wextra -Wno-unused-parameter)
if(LC_WARNINGS_AS_ERRORS)
  target_compile_options(lc_options INTERFACE -Werror)
endif()
if(LC_SANITIZE)
  target_compile_options(lc_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                              -fno-sanitize-recover=undefined)
  target_link_options(lc_options INTERFACE -fsanitize=address,undefined)
endif()
# TBB's concurrent_hash_map, which OpenVDB's tree headers instantiate, downcasts a sentinel pointer (value 3) in
# its iterators: UBSan's alignment check stops on it in every use of an OpenVDB tree. Off for the sources that
# include those headers (source options come after the target's, so this one wins).
set(LC_OPENVDB_SANITIZE_FLAGS $<$<BOOL:${LC_SANITIZE}>:-fno-sanitize=alignment>)
target_compile_definitions(lc_options INTERFACE LC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The layers, each a target that links only the layers below it: base <- bounds <- integrator <- host
# (../shared/design/architecture.md). There is no repository-wide include folder: a target's include root is a
# folder of the build tree holding a link to its own source folder alone, so `#include "host/..."` does not
# compile in bounds/ or integrator/ (and tests/layers/check_layers.cmake says so by name in CTest).
function(lc_layer_include target folder)
  set(root ${PROJECT_BINARY_DIR}/layers/${folder})
  if(NOT IS_SYMLINK ${root}/${folder})
    file(MAKE_DIRECTORY ${root})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${folder} ${root}/${folder} SYMBOLIC)
  endif()
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "EXECUTABLE")
    target_include_directories(${target} PRIVATE ${root})
  else()
    target_include_directories(${target} PUBLIC ${root})
  endif()
endfunction()

add_subdirectory(base)
add_subdirectory(bounds)
add_subdirectory(integrator)
add_subdirectory(host)
add_subdirectory(bench)  # C++ benchmarks (lc_shadow_queries)
if(LC_FUZZ)
  add_subdirectory(fuzz)
endif()

if(LC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
