# The glTF 2 models of Debian's assimp-testmodels (broken and valid ones) through the CLI:
# the one assimp-corpus test. It skips, saying so, when the package is absent.
add_executable(gp_assimp_tests ${CMAKE_CURRENT_LIST_DIR}/assimp_corpus_test.cpp)
target_compile_options(gp_assimp_tests PRIVATE ${GP_WARNINGS})
target_compile_definitions(gp_assimp_tests PRIVATE ${GP_TEST_DEFS}
  GP_ASSIMP_MODELS="/usr/share/assimp/models/glTF2")
target_include_directories(gp_assimp_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)  # run_cli.h
target_link_libraries(gp_assimp_tests PRIVATE gp_loader GTest::gtest_main)  # gp::readImageFile
add_dependencies(gp_assimp_tests gltf-preview)
add_test(NAME assimp.corpus COMMAND gp_assimp_tests)
set_tests_properties(assimp.corpus PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]" TIMEOUT 1200)
