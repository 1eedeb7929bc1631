cmake_minimum_required(VERSION 3.25)
project(Penumbra VERSION 0.1.0 LANGUAGES C CXX)

# Penumbra: precomputed-lighting module. See docs/ARCHITECTURE.md for the layout of the tree.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Build types: Release, Debug, RelWithDebInfo and Asan (AddressSanitizer + UndefinedBehaviorSanitizer).
set(CMAKE_CXX_FLAGS_ASAN "-O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined"
    CACHE STRING "" FORCE)
set(CMAKE_C_FLAGS_ASAN "${CMAKE_CXX_FLAGS_ASAN}" CACHE STRING "" FORCE)
set(CMAKE_EXE_LINKER_FLAGS_ASAN "-fsanitize=address,undefined" CACHE STRING "" FORCE)
set(CMAKE_SHARED_LINKER_FLAGS_ASAN "-fsanitize=address,undefined" CACHE STRING "" FORCE)

option(PENUMBRA_BUILD_TESTS "Build the test suite" ON)
option(PENUMBRA_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(PENUMBRA_BUILD_EDITOR "Build the GLFW + Dear ImGui editor" ON)
option(PENUMBRA_GL_TESTS "Register tests that need an OpenGL context (EGL surfaceless)" ON)
set(PENUMBRA_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "Real test data (meshes, HDR maps)")

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
  set(CMAKE_C_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

add_compile_options(-Wall -Wextra -Wno-unused-parameter)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_SOURCE_DIR}/cmake")
include(PenumbraDependencies)
include(PenumbraEmbed)

add_subdirectory(runtime)
add_subdirectory(bake)
add_subdirectory(tools)
add_subdirectory(samples)
if(PENUMBRA_BUILD_EDITOR)
  add_subdirectory(editor)
endif()
if(PENUMBRA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
