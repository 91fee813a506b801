# The worker's sandbox (docs/limits.md): the test build of the CLI with its escape hook
# (gltf-preview-sandbox-test, viewer/CMakeLists.txt) and a helper that hides Landlock or
# seccomp from what it runs.
add_executable(gp_without_kernel_feature ${CMAKE_CURRENT_LIST_DIR}/without_kernel_feature.cpp)
target_compile_options(gp_without_kernel_feature PRIVATE ${GP_WARNINGS})
target_link_libraries(gp_without_kernel_feature PRIVATE PkgConfig::SECCOMP)

add_executable(gp_sandbox_tests ${CMAKE_CURRENT_LIST_DIR}/sandbox_test.cpp ${CMAKE_SOURCE_DIR}/viewer/app/cli/sandbox.cpp)
target_compile_options(gp_sandbox_tests PRIVATE ${GP_WARNINGS})
target_compile_definitions(gp_sandbox_tests PRIVATE GP_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  GP_BINARY_DIR="${CMAKE_BINARY_DIR}" GP_CLI="$<TARGET_FILE:gltf-preview-sandbox-test>"
  GP_SHIPPED_CLI="$<TARGET_FILE:gltf-preview>" GP_WITHOUT="$<TARGET_FILE:gp_without_kernel_feature>"
  $<$<BOOL:${GP_SANITIZE}>:GP_SANITIZE_BUILD=1> GP_NO_GL_HEADERS)
target_include_directories(gp_sandbox_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests/support ${CMAKE_SOURCE_DIR}/viewer/app
  ${CMAKE_SOURCE_DIR}/loader)
target_link_libraries(gp_sandbox_tests PRIVATE GTest::gtest_main PkgConfig::SECCOMP)
add_dependencies(gp_sandbox_tests gltf-preview gltf-preview-sandbox-test gp_without_kernel_feature)
gtest_discover_tests(gp_sandbox_tests TEST_PREFIX "sandbox." DISCOVERY_TIMEOUT 60)
