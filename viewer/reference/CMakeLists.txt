# The CPU reference renderer (--renderer cpu): no GL calls, no context.
# Also built on gp_plan_hooks (gp_reference_hooks) for the benchmark that links that build.
foreach(suffix "" "_hooks")
  add_library(gp_reference${suffix} STATIC cpu_renderer.cpp)
  target_include_directories(gp_reference${suffix} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(gp_reference${suffix} PRIVATE ${GP_WARNINGS})
  target_link_libraries(gp_reference${suffix} PUBLIC gp_plan${suffix} gp_loader glm::glm)
  target_compile_definitions(gp_reference${suffix} PRIVATE GP_NO_GL_HEADERS)
endforeach()
set_target_properties(gp_reference_hooks PROPERTIES EXCLUDE_FROM_ALL ON)
target_link_libraries(gltf-preview PRIVATE gp_reference)
