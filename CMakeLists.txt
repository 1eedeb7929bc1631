cmake_minimum_required(VERSION 3.25)
project(Penumbra VERSION 0.2.0 LANGUAGES C CXX)

# Penumbra: precomputed-lighting module. See docs/ARCHITECTURE.md for the layout of the tree and
# docs/EMBEDDING.md for find_package(Penumbra) / add_subdirectory use from a game.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Build types: Release, Debug, RelWithDebInfo and Asan (AddressSanitizer + UndefinedBehaviorSanitizer).
# Asan keeps line tables only (-g1): the sanitizers' reports still name file:line, and compiling
# takes half the time of full -g (a test file 58 s -> 27 s), which CI pays for every file.
set(CMAKE_CXX_FLAGS_ASAN "-O1 -g1 -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined"
    CACHE STRING "" FORCE)
set(CMAKE_C_FLAGS_ASAN "${CMAKE_CXX_FLAGS_ASAN}" CACHE STRING "" FORCE)
set(CMAKE_EXE_LINKER_FLAGS_ASAN "-fsanitize=address,undefined" CACHE STRING "" FORCE)
set(CMAKE_SHARED_LINKER_FLAGS_ASAN "-fsanitize=address,undefined" CACHE STRING "" FORCE)

# What a game links needs GLM (and libepoxy for GL) only: PENUMBRA_RUNTIME_ONLY builds just that
# (core, runtime, gl, scene, the headless context) and the samples, without any bake dependency.
option(PENUMBRA_RUNTIME_ONLY "Build only the runtime libraries (GLM + libepoxy) and the samples" OFF)
if(PENUMBRA_RUNTIME_ONLY)
  set(tools_default OFF)
else()
  set(tools_default ${PROJECT_IS_TOP_LEVEL})
endif()
option(PENUMBRA_BUILD_TOOLS "Build the bake libraries and the programs (penumbra-bake, -render, ...)"
       ${PROJECT_IS_TOP_LEVEL})
option(PENUMBRA_BUILD_TESTS "Build the test suite" ${tools_default})
option(PENUMBRA_BUILD_BENCHMARKS "Build the Google Benchmark targets" ${tools_default})
option(PENUMBRA_BUILD_EDITOR "Build the GLFW + Dear ImGui editor" ${tools_default})
option(PENUMBRA_BUILD_SAMPLES "Build samples/ (needs GLFW)" ${PROJECT_IS_TOP_LEVEL})
option(PENUMBRA_GL_TESTS "Register tests that need an OpenGL context (EGL surfaceless)" ON)
option(PENUMBRA_INSTALL "Install the libraries, headers, programs and the CMake package" ${PROJECT_IS_TOP_LEVEL})
set(PENUMBRA_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Real test data (meshes, HDR maps)")
if(PENUMBRA_RUNTIME_ONLY)
  set(PENUMBRA_BUILD_TOOLS OFF)
  set(PENUMBRA_BUILD_TESTS OFF)
  set(PENUMBRA_BUILD_BENCHMARKS OFF)
  set(PENUMBRA_BUILD_EDITOR OFF)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND PROJECT_IS_TOP_LEVEL)
  # ccache caches a compile that uses a precompiled header only with this sloppiness (its
  # manual, "Precompiled headers"); the headers' contents are still hashed.
  set(launcher "${CMAKE_COMMAND}" -E env CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime
      "${CCACHE_PROGRAM}")
  set(CMAKE_CXX_COMPILER_LAUNCHER ${launcher})
  set(CMAKE_C_COMPILER_LAUNCHER ${launcher})
endif()

add_compile_options(-Wall -Wextra -Wno-unused-parameter)

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(PenumbraRuntimeDependencies)
if(PENUMBRA_BUILD_TOOLS)
  include(PenumbraDependencies)
endif()
include(PenumbraEmbed)

add_subdirectory(runtime)
if(PENUMBRA_BUILD_TOOLS)
  add_subdirectory(bake)
  add_subdirectory(tools)
endif()
if(PENUMBRA_BUILD_SAMPLES)
  add_subdirectory(samples)
endif()
if(PENUMBRA_BUILD_EDITOR AND PENUMBRA_BUILD_TOOLS)
  add_subdirectory(editor)
endif()
if(PENUMBRA_BUILD_TESTS AND PENUMBRA_BUILD_TOOLS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PENUMBRA_INSTALL)
  include(PenumbraInstall)
endif()
include(PenumbraVersion)  # --version: the source revision, for the programs above
