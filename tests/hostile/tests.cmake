# Hostile and broken input: the tests/data/hostile/ corpus through loadScene (exact
# messages and statuses), the limits, and --limit / --timeout through the CLI.
add_executable(gp_hostile_tests ${CMAKE_CURRENT_LIST_DIR}/hostile_test.cpp)
target_compile_options(gp_hostile_tests PRIVATE ${GP_WARNINGS})
# GP_TEST_CLI: the test build of the command line (GP_TEST_HOOKS), for a worker's stall or crash.
target_compile_definitions(gp_hostile_tests PRIVATE ${GP_TEST_DEFS}
                           GP_TEST_CLI="$<TARGET_FILE:gltf-preview-sandbox-test>")
target_include_directories(gp_hostile_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)  # run_cli.h
target_link_libraries(gp_hostile_tests PRIVATE gp_loader GTest::gtest_main)
add_dependencies(gp_hostile_tests gltf-preview gltf-preview-sandbox-test)
gtest_discover_tests(gp_hostile_tests TEST_PREFIX "hostile." DISCOVERY_TIMEOUT 60)
