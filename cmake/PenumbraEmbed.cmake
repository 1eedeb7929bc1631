# penumbra_embed_shaders(<target> <namespace> <file>...)
# Embeds real .vert/.frag files as C++ string constants (one generated .cpp per file), after
# validating each with glslangValidator at build time when it is installed. The constant is named
# after the file: foo_bar.vert -> k_foo_bar_vert, declared by the caller's own header.
find_program(GLSLANG_VALIDATOR glslangValidator)

function(penumbra_embed_shaders target ns)
  foreach(src IN LISTS ARGN)
    get_filename_component(abs "${src}" ABSOLUTE)
    get_filename_component(name "${src}" NAME)
    string(MAKE_C_IDENTIFIER "k_${name}" ident)
    set(out "${CMAKE_CURRENT_BINARY_DIR}/embedded/${name}.cpp")
    set(deps "${abs}" "${PROJECT_SOURCE_DIR}/cmake/EmbedFile.cmake")
    set(validate "")
    if(GLSLANG_VALIDATOR AND name MATCHES "\\.glsl$")
      # An include for engines' own programs: validated as a vertex shader behind a #version.
      set(wrapped "${CMAKE_CURRENT_BINARY_DIR}/embedded/${name}.vert")
      set(validate COMMAND "${CMAKE_COMMAND}" -DIN=${abs} -DOUT=${wrapped}
                           -P "${PROJECT_SOURCE_DIR}/cmake/WrapGlsl.cmake"
                   COMMAND "${GLSLANG_VALIDATOR}" "${wrapped}")
    elseif(GLSLANG_VALIDATOR)
      set(validate COMMAND "${GLSLANG_VALIDATOR}" "${abs}")
    endif()
    add_custom_command(
      OUTPUT "${out}"
      ${validate}
      COMMAND "${CMAKE_COMMAND}" -DIN=${abs} -DOUT=${out} -DIDENT=${ident} -DNS=${ns}
              -P "${PROJECT_SOURCE_DIR}/cmake/EmbedFile.cmake"
      DEPENDS ${deps}
      COMMENT "Validating and embedding shader ${name}"
      VERBATIM)
    target_sources(${target} PRIVATE "${out}")
  endforeach()
endfunction()
