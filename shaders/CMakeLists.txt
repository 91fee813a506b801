# Embeds the GLSL sources into the binary, so the installed tool needs no source tree.
set(GP_SHADER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/preview.vert ${CMAKE_CURRENT_SOURCE_DIR}/preview.frag)
string(REPLACE ";" "|" GP_SHADER_LIST "${GP_SHADER_SOURCES}")
set(GP_EMBEDDED ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp)
add_custom_command(
  OUTPUT ${GP_EMBEDDED}
  COMMAND ${CMAKE_COMMAND} -DOUT=${GP_EMBEDDED} "-DSOURCES=${GP_SHADER_LIST}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  DEPENDS ${GP_SHADER_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  COMMENT "Embedding shaders" VERBATIM)
add_library(gp_shaders STATIC ${GP_EMBEDDED})
target_include_directories(gp_shaders PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
