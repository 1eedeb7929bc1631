# The source revision every program reports with --version: `git describe --always --dirty` when
# CMake configures the tree ("unknown" outside a git work tree or without git; reconfigure to
# refresh it). Included at the end of the top-level CMakeLists.txt, once the program targets exist,
# and given to those programs only: a commit recompiles their main files, not the libraries, and
# packs never contain it (their bytes must not depend on the build).
set(PENUMBRA_REVISION "unknown")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND "${GIT_EXECUTABLE}" describe --always --dirty
                  WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
                  OUTPUT_VARIABLE revision OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE result ERROR_QUIET)
  if(result EQUAL 0 AND revision)
    set(PENUMBRA_REVISION "${revision}")
  endif()
endif()
foreach(program penumbra-bake penumbra-render penumbra-bench penumbra-editor penumbra-scene-paths)
  if(NOT TARGET ${program})
    continue()
  endif()
  get_target_property(definitions ${program} COMPILE_DEFINITIONS)
  if(NOT definitions MATCHES "PENUMBRA_VERSION=")
    target_compile_definitions(${program} PRIVATE PENUMBRA_VERSION="${PROJECT_VERSION}")
  endif()
  # A program naming its one --version source gets the revision there only (outside its
  # precompiled header, which must not change with every commit); the others on the whole target.
  get_target_property(version_source ${program} PENUMBRA_VERSION_SOURCE)
  if(version_source)
    set_source_files_properties("${version_source}" TARGET_DIRECTORY ${program} PROPERTIES
      COMPILE_DEFINITIONS "PENUMBRA_REVISION=\"${PENUMBRA_REVISION}\""
      SKIP_PRECOMPILE_HEADERS ON)
  else()
    target_compile_definitions(${program} PRIVATE PENUMBRA_REVISION="${PENUMBRA_REVISION}")
  endif()
endforeach()
