# Batches beyond one machine (docs/scale.md): --shard, --skip-unchanged and its manifest,
# atomic outputs (the test build's kill during an image's encode, GP_TEST_KILL_IN_ENCODE,
# viewer/CMakeLists.txt), report merge.
add_executable(gp_scale_tests ${CMAKE_CURRENT_LIST_DIR}/scale_test.cpp)
target_compile_options(gp_scale_tests PRIVATE ${GP_WARNINGS})
target_compile_definitions(gp_scale_tests PRIVATE GP_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  GP_BINARY_DIR="${CMAKE_BINARY_DIR}" GP_CLI="$<TARGET_FILE:gltf-preview-sandbox-test>")
target_include_directories(gp_scale_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
target_link_libraries(gp_scale_tests PRIVATE gp_app GTest::gtest_main nlohmann_json::nlohmann_json)
add_dependencies(gp_scale_tests gltf-preview-sandbox-test gltf-preview-oiio)
gtest_discover_tests(gp_scale_tests TEST_PREFIX "scale." DISCOVERY_TIMEOUT 60)
