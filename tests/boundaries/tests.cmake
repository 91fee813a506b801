# Layering checks over the source tree (no build needed): tests/boundaries/check_boundaries.sh.
foreach(rule app-no-gl glfw-in-platform)
  add_test(NAME boundaries.${rule}
    COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/check_boundaries.sh ${CMAKE_SOURCE_DIR} ${rule})
endforeach()
