# The CPU reference renderer (--renderer cpu): no GL calls, no context.
add_library(gp_reference STATIC cpu_renderer.cpp)
target_include_directories(gp_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(gp_reference PRIVATE ${GP_WARNINGS})
target_link_libraries(gp_reference PUBLIC gp_plan gp_loader glm::glm)
target_compile_definitions(gp_reference PRIVATE GP_NO_GL_HEADERS)
target_link_libraries(gltf-preview PRIVATE gp_reference)
