# penumbra-bench: error against time for every quality knob (`penumbra-bench accuracy`), with a
# matplotlib script (plot_accuracy.py) copied next to the binary and installed beside it.
if(NOT (TARGET penumbra_transfer AND TARGET penumbra_import AND TARGET penumbra_env
        AND TARGET penumbra_runtime AND TARGET penumbra_wavelet_bake AND TARGET penumbra_plan
        AND TARGET penumbra_inverse AND TARGET penumbra_cpca))
  message(STATUS "penumbra-bench: a library it needs is missing; not built")
  return()
endif()
set(dir "${CMAKE_CURRENT_SOURCE_DIR}/src")
add_library(penumbra_accuracy STATIC "${dir}/accuracy_measure.cpp" "${dir}/accuracy_reference.cpp"
                                     "${dir}/accuracy_sweep.cpp" "${dir}/accuracy_run.cpp"
                                     "${dir}/accuracy_inverse.cpp" "${dir}/accuracy_glossy.cpp"
                                     "${dir}/accuracy_triple.cpp" "${dir}/accuracy_light_field.cpp")
target_include_directories(penumbra_accuracy PUBLIC "${dir}")
target_link_libraries(penumbra_accuracy PUBLIC penumbra_wavelet_bake penumbra_transfer
                                               penumbra_import penumbra_runtime penumbra_core
                                               penumbra_inverse penumbra_cpca penumbra_scene glm::glm)

add_executable(penumbra-bench "${dir}/main.cpp")
target_link_libraries(penumbra-bench PRIVATE penumbra_accuracy penumbra_plan penumbra_env CLI11::CLI11)
target_compile_definitions(penumbra-bench PRIVATE
  PENUMBRA_BENCH_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
add_custom_command(TARGET penumbra-bench POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different "${CMAKE_CURRENT_SOURCE_DIR}/plot_accuracy.py"
          "$<TARGET_FILE_DIR:penumbra-bench>/plot_accuracy.py")
install(TARGETS penumbra-bench RUNTIME DESTINATION bin)
install(PROGRAMS plot_accuracy.py DESTINATION bin)
