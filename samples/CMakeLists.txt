# samples/: small programs that embed the runtime the way a game would.
file(GLOB parts LIST_DIRECTORIES true CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*")
foreach(part IN LISTS parts)
  if(IS_DIRECTORY "${part}" AND EXISTS "${part}/CMakeLists.txt")
    add_subdirectory("${part}")
  endif()
endforeach()
