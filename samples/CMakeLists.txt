# samples/: programs that embed Penumbra the way a game does. Built in the tree (Penumbra's own
# targets) or on its own against an installed package:
#   cmake -S samples -B build/samples -DCMAKE_PREFIX_PATH=<prefix> && cmake --build build/samples
cmake_minimum_required(VERSION 3.25)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(PenumbraSamples LANGUAGES C CXX)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  find_package(Penumbra 0.2 REQUIRED COMPONENTS scene headless)
endif()

find_package(glfw3 3.3 REQUIRED)
# stb_image_write (header-only, Debian's libstb-dev) for the headless twin's PNG.
find_path(PENUMBRA_SAMPLES_STB_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)
add_library(stb_write INTERFACE)
target_include_directories(stb_write SYSTEM INTERFACE "${PENUMBRA_SAMPLES_STB_DIR}")

add_subdirectory(game_loop)
