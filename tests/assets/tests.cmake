# Real assets (issue 9): the assimp-testmodels glTF 2.0 corpus through the command line.
# The hand-written files of tests/data/assets/ are tested in gp_unit_tests (tests/unit/assets_*)
# and gp_gl_tests (tests/gl/assets_*), and by the render.assets_* baselines.
file(GLOB GP_ASSETS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/*.cpp)
add_executable(gp_assets_tests ${GP_ASSETS_SOURCES})
target_compile_options(gp_assets_tests PRIVATE ${GP_WARNINGS})
target_compile_definitions(gp_assets_tests PRIVATE ${GP_TEST_DEFS})
target_link_libraries(gp_assets_tests PRIVATE gp_loader GTest::gtest_main)
add_dependencies(gp_assets_tests gltf-preview)
gtest_discover_tests(gp_assets_tests TEST_PREFIX "assets." DISCOVERY_TIMEOUT 60)
