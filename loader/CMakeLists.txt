add_library(gp_loader STATIC gltf_loader.cpp image.cpp image_png.cpp image_jpeg.cpp metrics.cpp tangents.cpp
  validate.cpp fs_confine.cpp panorama.cpp prefilter.cpp cache_file.cpp sh9.cpp compressed.cpp module_open.cpp mipmaps.cpp env_cache.cpp)
target_include_directories(gp_loader PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(gp_loader PRIVATE ${GP_WARNINGS})
target_compile_definitions(gp_loader PRIVATE GP_NO_GL_HEADERS)  # viewer/gl/gl.h
# PNG and JPEG: libpng and libjpeg-turbo, security-maintained and fuzzed upstream.
target_link_libraries(gp_loader PUBLIC glm::glm PRIVATE TinyGLTF::TinyGLTF PNG::PNG PkgConfig::TURBOJPEG
                      meshoptimizer::meshoptimizer ${CMAKE_DL_LIBS})

# OpenImageIO lives in a module opened on first use (image_oiio.h): a PNG/JPEG render
# never loads its ~260 shared libraries.
add_library(gltf-preview-oiio MODULE image_oiio.cpp)
set_target_properties(gltf-preview-oiio PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/viewer
                      CXX_VISIBILITY_PRESET hidden)
target_compile_options(gltf-preview-oiio PRIVATE ${GP_WARNINGS})
target_compile_definitions(gltf-preview-oiio PRIVATE GP_NO_GL_HEADERS)
target_include_directories(gltf-preview-oiio PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gltf-preview-oiio PRIVATE PkgConfig::OIIO glm::glm)
add_dependencies(gp_loader gltf-preview-oiio)
# Looked up as ../lib/gltf-preview/ from the executable (module_open.h).
install(TARGETS gltf-preview-oiio LIBRARY DESTINATION lib/gltf-preview)
target_compile_definitions(gp_loader PUBLIC GLM_FORCE_XYZW_ONLY)

# Draco and WebP, likewise in modules opened for the files that use them (module_open.h):
# a PNG/JPEG render maps neither libdraco nor libwebp.
foreach(codec draco webp)
  add_library(gltf-preview-${codec} MODULE ${codec}_module.cpp)
  set_target_properties(gltf-preview-${codec} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/viewer
                        CXX_VISIBILITY_PRESET hidden)
  target_compile_options(gltf-preview-${codec} PRIVATE ${GP_WARNINGS})
  target_compile_definitions(gltf-preview-${codec} PRIVATE GP_NO_GL_HEADERS)
  target_include_directories(gltf-preview-${codec} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  add_dependencies(gp_loader gltf-preview-${codec})
  install(TARGETS gltf-preview-${codec} LIBRARY DESTINATION lib/gltf-preview)
endforeach()
target_link_libraries(gltf-preview-draco PRIVATE PkgConfig::DRACO)
target_link_libraries(gltf-preview-webp PRIVATE PkgConfig::WEBP)
set_source_files_properties(module_open.cpp PROPERTIES COMPILE_DEFINITIONS
  GP_MODULE_BUILD_DIR="${CMAKE_BINARY_DIR}/viewer")
