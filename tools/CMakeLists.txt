# tools/: programs other than penumbra-bake (penumbra-render, penumbra-bench) and the demo driver.
file(GLOB parts LIST_DIRECTORIES true CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*")
foreach(part IN LISTS parts)
  if(IS_DIRECTORY "${part}" AND EXISTS "${part}/CMakeLists.txt")
    add_subdirectory("${part}")
  endif()
endforeach()
