# Tests: unit/ (no GL), gl/ (an OSMesa context), render tests that drive the CLI against
# baselines/, and the glTF validator over samples/. Each folder's *.cpp files are picked up.
find_package(GTest REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
include(GoogleTest)

set(GP_TEST_DEFS GP_SOURCE_DIR="${CMAKE_SOURCE_DIR}" GP_BINARY_DIR="${CMAKE_BINARY_DIR}"
    GP_CLI="$<TARGET_FILE:gltf-preview>")

file(GLOB GP_UNIT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(gp_unit_tests ${GP_UNIT_SOURCES})
target_compile_options(gp_unit_tests PRIVATE ${GP_WARNINGS})
target_compile_definitions(gp_unit_tests PRIVATE ${GP_TEST_DEFS})
target_include_directories(gp_unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(gp_unit_tests PRIVATE gp_app gp_render gp_loader GTest::gtest_main nlohmann_json::nlohmann_json)
add_dependencies(gp_unit_tests gltf-preview)
gtest_discover_tests(gp_unit_tests TEST_PREFIX "unit." DISCOVERY_TIMEOUT 60)

file(GLOB GP_GL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gl/*.cpp)
# The numerics audits (docs/numerics.md) need the renderer's test build (gp_render_hooks:
# viewer/CMakeLists.txt), in a program of their own, which links no shipped build of the plan.
set(GP_AUDIT_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/gl/numerics_render_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/gl/pbr_render_test.cpp)
list(REMOVE_ITEM GP_GL_SOURCES ${GP_AUDIT_SOURCES})
add_executable(gp_gl_tests ${GP_GL_SOURCES} support/gl_support.cpp)
add_executable(gp_audit_tests ${GP_AUDIT_SOURCES} support/gl_support.cpp)
target_link_libraries(gp_gl_tests PRIVATE gp_render gp_osmesa gp_loader GTest::gtest_main)
target_link_libraries(gp_audit_tests PRIVATE gp_render_hooks gp_osmesa gp_loader GTest::gtest_main)
foreach(t gp_gl_tests gp_audit_tests)
  target_compile_options(${t} PRIVATE ${GP_WARNINGS})
  target_compile_definitions(${t} PRIVATE ${GP_TEST_DEFS})
  target_include_directories(${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  gtest_discover_tests(${t} TEST_PREFIX "gl." DISCOVERY_TIMEOUT 60)
endforeach()

# Render tests: the CLI renders a sample and compares it with its baseline at the
# tolerance of conventions.md. Outputs (and, on a mismatch, .actual/.diff images) go to
# the build tree, never into the source tree.
set(GP_RENDER_OUT ${CMAKE_BINARY_DIR}/render-out)
set(GP_BASELINES ${CMAKE_CURRENT_SOURCE_DIR}/baselines)
add_custom_target(update-baselines COMMENT "Rewriting tests/baselines/ (look at every changed image)")
# These run with --sandbox on: each render parses in a worker under Landlock and seccomp
# (docs/limits.md), which must not change a pixel. The EGL ones run in one process.
function(gp_render_test name scene)
  add_test(NAME render.${name}
    COMMAND gltf-preview render ${CMAKE_SOURCE_DIR}/${scene} ${ARGN} --sandbox on
            -o ${GP_RENDER_OUT}/${name}.png --reference ${GP_BASELINES}/${name}.png
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  add_custom_command(TARGET update-baselines POST_BUILD
    COMMAND gltf-preview render ${CMAKE_SOURCE_DIR}/${scene} ${ARGN} -o ${GP_BASELINES}/${name}.png
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} VERBATIM)
endfunction()
# The same render on another headless backend, against the same baseline.
function(gp_render_test_on backend name scene)
  add_test(NAME render.${backend}.${name}
    COMMAND gltf-preview render ${CMAKE_SOURCE_DIR}/${scene} ${ARGN} --backend ${backend}
            -o ${GP_RENDER_OUT}/${backend}/${name}.png --reference ${GP_BASELINES}/${name}.png
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endfunction()
include(${CMAKE_CURRENT_SOURCE_DIR}/render/render_tests.cmake)
add_dependencies(update-baselines gltf-preview)

find_program(GP_NPM npm)
if(GP_NPM)
  add_test(NAME samples.gltf_validator COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/validate_samples.sh)
endif()

# Further test groups each keep their CMake lines in tests/<group>/tests.cmake.
file(GLOB GP_TEST_FRAGMENTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/tests.cmake)
foreach(fragment IN LISTS GP_TEST_FRAGMENTS)
  include(${fragment})
endforeach()
