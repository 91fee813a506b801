# The plan (viewer/plan/): gl/plan_variants_test.cpp runs `gltf-preview info` and builds the
# render settings from the parsed options as the front ends do (gp_app's renderSettings).
target_link_libraries(gp_gl_tests PRIVATE gp_app nlohmann_json::nlohmann_json)
target_include_directories(gp_gl_tests PRIVATE ${CMAKE_SOURCE_DIR}/viewer/app)
add_dependencies(gp_gl_tests gltf-preview)
