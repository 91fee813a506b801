add_test(NAME thumbnailer.installed_exec_line
  COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/installed_thumbnailer.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
