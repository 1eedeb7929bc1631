# Installs Penumbra as a CMake package (docs/EMBEDDING.md): find_package(Penumbra) then
# Penumbra::runtime (pack and scene reading, lighting, path choice; GLM only), Penumbra::gl and
# Penumbra::scene (OpenGL through libepoxy), Penumbra::headless (an EGL context) and, when the bake
# was built, Penumbra::bake (every bake library), plus the programs and public headers.
include(CMakePackageConfigHelpers)
set(PENUMBRA_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/Penumbra")

install(TARGETS penumbra_core penumbra_runtime EXPORT PenumbraRuntimeTargets
        ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}")
install(EXPORT PenumbraRuntimeTargets NAMESPACE Penumbra:: DESTINATION "${PENUMBRA_CMAKE_DIR}")
install(TARGETS penumbra_gl penumbra_scene penumbra_gl_headless EXPORT PenumbraGlTargets
        ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}")
install(EXPORT PenumbraGlTargets NAMESPACE Penumbra:: DESTINATION "${PENUMBRA_CMAKE_DIR}")
install(DIRECTORY "${PROJECT_SOURCE_DIR}/runtime/include/penumbra"
        DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")

set(PENUMBRA_PACKAGE_HAS_BAKE OFF)
if(TARGET penumbra_bake)
  set(PENUMBRA_PACKAGE_HAS_BAKE ON)
  get_property(bakeLibs GLOBAL PROPERTY PENUMBRA_BAKE_LIBRARIES)
  set_target_properties(penumbra_stb PROPERTIES EXPORT_NAME bake_stb_headers)
  set_target_properties(penumbra_openmesh PROPERTIES EXPORT_NAME bake_openmesh)
  install(TARGETS ${bakeLibs} penumbra_bake penumbra_stb penumbra_openmesh
          EXPORT PenumbraBakeTargets ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}")
  install(EXPORT PenumbraBakeTargets NAMESPACE Penumbra:: DESTINATION "${PENUMBRA_CMAKE_DIR}")
  foreach(part env import io pack plan transfer wavelet inverse)
    install(DIRECTORY "${PROJECT_SOURCE_DIR}/bake/${part}/include/penumbra"
            DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
  endforeach()
  set(programs penumbra-bake penumbra-render penumbra-scene-paths penumbra-editor)
  foreach(p IN LISTS programs)
    if(TARGET ${p})
      install(TARGETS ${p} RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
    endif()
  endforeach()
endif()

configure_package_config_file("${PROJECT_SOURCE_DIR}/cmake/PenumbraConfig.cmake.in"
  "${PROJECT_BINARY_DIR}/PenumbraConfig.cmake" INSTALL_DESTINATION "${PENUMBRA_CMAKE_DIR}")
write_basic_package_version_file("${PROJECT_BINARY_DIR}/PenumbraConfigVersion.cmake"
  VERSION "${PROJECT_VERSION}" COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/PenumbraConfig.cmake"
              "${PROJECT_BINARY_DIR}/PenumbraConfigVersion.cmake"
        DESTINATION "${PENUMBRA_CMAKE_DIR}")
