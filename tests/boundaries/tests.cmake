# Layering checks over the source tree (no build needed): tests/boundaries/check_boundaries.sh.
foreach(rule app-no-gl glfw-in-platform tinygltf-in-gltf)
  add_test(NAME boundaries.${rule}
    COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/check_boundaries.sh ${CMAKE_SOURCE_DIR} ${rule})
endforeach()

# No CPU-only file compiles a GL header: the build's compile commands and the guard in
# viewer/gl/gl.h (tests/boundaries/check_no_gl_headers.sh).
get_target_property(GP_GLM_INCLUDES glm::glm INTERFACE_INCLUDE_DIRECTORIES)
if(NOT GP_GLM_INCLUDES)
  set(GP_GLM_INCLUDES "")
endif()
add_test(NAME boundaries.no-gl-headers
  COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/check_no_gl_headers.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}
          ${CMAKE_CXX_COMPILER} ${CMAKE_BINARY_DIR}/viewer/glad/include "${GP_GLM_INCLUDES}")
