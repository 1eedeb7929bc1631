# Exports to other engines, tested with those engines' own tools (docs/EXPORTS.md): Filament's
# cmgen (Debian libfilament-tools), three.js and the Khronos glTF validator under node (npm
# packages that build.sh installs, pinned, into build/node). A missing oracle skips a test on a
# developer's machine and fails it under CI=true (tests/cli/export_oracle.h).
if(TARGET penumbra-bake)
  find_program(PENUMBRA_CMGEN cmgen DOC "Filament's cmgen (Debian libfilament-tools): export oracle")
  find_program(PENUMBRA_NODE node DOC "node: runs the three.js and glTF validator oracles")
  set(PENUMBRA_NODE_MODULES "${PROJECT_SOURCE_DIR}/build/node/node_modules" CACHE PATH
      "node_modules holding the npm packages three and gltf-validator (build.sh installs them)")

  # penumbra_export_test(NAME LIBS...): tests/cli/NAME.cpp, label cli, with every oracle's path.
  function(penumbra_export_test name)
    penumbra_add_gtest(${name} SOURCES ${PENUMBRA_TEST_DIR}/${name}.cpp
      LIBS nlohmann_json::nlohmann_json ${ARGN} LABELS cli)
    target_compile_definitions(${name} PRIVATE
      PENUMBRA_BAKE="$<TARGET_FILE:penumbra-bake>"
      PENUMBRA_CMGEN="${PENUMBRA_CMGEN}"
      PENUMBRA_NODE="${PENUMBRA_NODE}"
      PENUMBRA_NODE_MODULES="${PENUMBRA_NODE_MODULES}"
      PENUMBRA_ORACLES="${PROJECT_SOURCE_DIR}/tools/oracles")
    add_dependencies(${name} penumbra-bake)
  endfunction()

  # Filament: `irradiance` exports against cmgen's sh.txt for the same map (equirect in both
  # mappings, a cube as a cross); cmgen's sh.txt as a scene environment.
  penumbra_export_test(export_cmgen_test penumbra_env penumbra_runtime)
  # three.js: LightProbeGenerator on six faces and getIrradianceAt against the exports.
  penumbra_export_test(export_threejs_test penumbra_core)
  # Unity: the published ShadeSH9 polynomial at mirrored directions against the irradiance.
  penumbra_export_test(export_unity_test penumbra_core)
  # glTF: `export-gltf` through the Khronos validator and back through three.js's GLTFLoader.
  penumbra_export_test(export_gltf_test penumbra_runtime)
endif()
