add_library(gp_loader STATIC gltf_loader.cpp image.cpp metrics.cpp
  validate.cpp fs_confine.cpp)
target_include_directories(gp_loader PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(gp_loader PRIVATE ${GP_WARNINGS})
target_link_libraries(gp_loader PUBLIC glm::glm PRIVATE TinyGLTF::TinyGLTF PkgConfig::OIIO)
target_compile_definitions(gp_loader PUBLIC GLM_FORCE_XYZW_ONLY)
