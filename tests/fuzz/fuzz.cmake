# libFuzzer targets (tests/fuzz/*_fuzz.cpp) and one short ctest each (label "fuzz", 15 s by
# default). Built only with clang: when CMAKE_CXX_COMPILER is clang++, or PENUMBRA_FUZZ=ON (which
# then insists on clang). tools/fuzz/run_fuzzers.sh configures build/fuzz with the libraries
# instrumented (-fsanitize=fuzzer-no-link,address,undefined) and runs each target for N seconds.
# Seed corpora are copied from PENUMBRA_DATA_DIR into the build dir when the test runs; nothing
# from shared/data is committed.
option(PENUMBRA_FUZZ "Build the libFuzzer targets (needs CMAKE_CXX_COMPILER=clang++)" OFF)
set(PENUMBRA_FUZZ_SECONDS 15 CACHE STRING "Seconds each fuzz ctest runs its target")
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  if(PENUMBRA_FUZZ)
    message(WARNING "PENUMBRA_FUZZ=ON needs CMAKE_CXX_COMPILER=clang++ (libFuzzer); fuzz targets "
                    "are not built with ${CMAKE_CXX_COMPILER_ID}")
  endif()
  return()
endif()

set(PENUMBRA_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)

# penumbra_add_fuzzer(NAME SOURCE x.cpp LIBS ... SEEDS <files relative to PENUMBRA_DATA_DIR or
#                     absolute> [SEEDGEN <target>] [MAX_LEN n] [DICT <libFuzzer dictionary>])
function(penumbra_add_fuzzer name)
  cmake_parse_arguments(F "" "SOURCE;SEEDGEN;MAX_LEN;DICT" "LIBS;SEEDS" ${ARGN})
  add_executable(${name} ${F_SOURCE})
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  target_compile_options(${name} PRIVATE -g -O1 ${PENUMBRA_FUZZ_FLAGS})
  target_link_options(${name} PRIVATE ${PENUMBRA_FUZZ_FLAGS})
  set(seeds "")
  foreach(s IN LISTS F_SEEDS)
    if(IS_ABSOLUTE "${s}")
      list(APPEND seeds "${s}")
    else()
      list(APPEND seeds "${PENUMBRA_DATA_DIR}/${s}")
    endif()
  endforeach()
  set(seedgen "")
  if(F_SEEDGEN)
    set(seedgen "$<TARGET_FILE:${F_SEEDGEN}>")
  endif()
  if(NOT F_MAX_LEN)
    set(F_MAX_LEN 65536)
  endif()
  string(REPLACE ";" "|" seeds_arg "${seeds}")
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} "-DFUZZER=$<TARGET_FILE:${name}>" "-DSEEDS=${seeds_arg}"
            "-DSEEDGEN=${seedgen}" "-DWORK=${PROJECT_BINARY_DIR}/fuzz-work/${name}"
            "-DSECONDS=${PENUMBRA_FUZZ_SECONDS}" "-DMAX_LEN=${F_MAX_LEN}" "-DDICT=${F_DICT}"
            -P "${PENUMBRA_TEST_DIR}/ctest/run_fuzz_test.cmake")
  math(EXPR budget "${PENUMBRA_FUZZ_SECONDS} + 120")
  set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT ${budget})
endfunction()

add_executable(penumbra_fuzz_pack_seeds ${PENUMBRA_TEST_DIR}/pack_fuzz_seeds.cpp)
target_link_libraries(penumbra_fuzz_pack_seeds PRIVATE penumbra_pack_writer)

penumbra_add_fuzzer(penumbra_fuzz_pack_reader SOURCE ${PENUMBRA_TEST_DIR}/pack_reader_fuzz.cpp
  LIBS penumbra_runtime SEEDGEN penumbra_fuzz_pack_seeds MAX_LEN 65536)
penumbra_add_fuzzer(penumbra_fuzz_gltf_import SOURCE ${PENUMBRA_TEST_DIR}/gltf_import_fuzz.cpp
  LIBS penumbra_import
  SEEDS meshes/suzi_draco.glb meshes/2CylinderEngine_draco/2CylinderEngine.gltf
        ${PENUMBRA_TEST_DIR}/seeds/triangle.gltf ${PENUMBRA_TEST_DIR}/seeds/triangle.glb
  MAX_LEN 131072 DICT ${PENUMBRA_TEST_DIR}/dict/gltf.dict)
# PLY / OBJ / OFF / STL (bake/import's own readers): counts against the bytes present.
penumbra_add_fuzzer(penumbra_fuzz_mesh_file SOURCE ${PENUMBRA_TEST_DIR}/mesh_file_fuzz.cpp
  LIBS penumbra_import
  SEEDS meshes/teapot.obj ${PENUMBRA_TEST_DIR}/seeds/quad.ply ${PENUMBRA_TEST_DIR}/seeds/tri_binary.ply
        ${PENUMBRA_TEST_DIR}/seeds/tet.off ${PENUMBRA_TEST_DIR}/seeds/quad.obj
        ${PENUMBRA_TEST_DIR}/seeds/tri_ascii.stl ${PENUMBRA_TEST_DIR}/seeds/tri_binary.stl
  MAX_LEN 65536 DICT ${PENUMBRA_TEST_DIR}/dict/mesh.dict)
penumbra_add_fuzzer(penumbra_fuzz_env_load SOURCE ${PENUMBRA_TEST_DIR}/env_load_fuzz.cpp
  LIBS penumbra_env
  SEEDS envmaps/spot1Lux.hdr envmaps/pisa_cube/px.hdr envmaps/blender_courtyard.exr
        ${PENUMBRA_TEST_DIR}/seeds/tiny_rle.hdr ${PENUMBRA_TEST_DIR}/seeds/tiny_half.exr
        ${PENUMBRA_TEST_DIR}/regressions/exr_huge_opaque_attribute.exr
        ${PENUMBRA_TEST_DIR}/regressions/exr_opaque_attribute_slow.exr
  MAX_LEN 131072)
# Scene files (bake/plan), when that stage is in the tree; seeded with the repo's sample scene.
if(TARGET penumbra_plan)
  penumbra_add_fuzzer(penumbra_fuzz_scene_file SOURCE ${PENUMBRA_TEST_DIR}/scene_file_fuzz.cpp
    LIBS penumbra_plan SEEDS ${PROJECT_SOURCE_DIR}/samples/scenes/demo.json MAX_LEN 16384)
endif()
