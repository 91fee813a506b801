# Three parts under one library (docs/architecture.md): gltf/ (parse, validate, build the
# scene; tinygltf only there, in .cpp files and internal headers), image/ (the decoders and
# encoders, the OpenImageIO and WebP modules, metrics, mipmaps, sRGB) and environment/ (the
# cube's sources, prefiltering, SH9, the BRDF, the batch's cache); at the top the public
# loader.h and scene.h and what all three share (exit codes, extensions, cache files,
# modules). Includes name the part: "image/image.h".
add_library(gp_loader STATIC gltf/gltf_loader.cpp gltf/validate.cpp gltf/fs_confine.cpp gltf/compressed.cpp
  gltf/tangents.cpp image/image.cpp image/image_png.cpp image/image_jpeg.cpp image/metrics.cpp image/mipmaps.cpp image/srgb.cpp
  environment/panorama.cpp environment/prefilter.cpp environment/sh9.cpp environment/env_cache.cpp cache_file.cpp
  module_open.cpp)
target_include_directories(gp_loader PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The Paeth filter of written PNGs runs twice as fast vectorised (docs/performance.md).
set_source_files_properties(image/image_png.cpp PROPERTIES COMPILE_OPTIONS -ftree-vectorize)
target_compile_options(gp_loader PRIVATE ${GP_WARNINGS})
target_compile_definitions(gp_loader PRIVATE GP_NO_GL_HEADERS)  # viewer/gl/gl.h
# PNG and JPEG: libpng and libjpeg-turbo, security-maintained and fuzzed upstream; libdeflate
# compresses the PNGs written.
target_link_libraries(gp_loader PUBLIC glm::glm PRIVATE TinyGLTF::TinyGLTF PNG::PNG PkgConfig::TURBOJPEG PkgConfig::DEFLATE
                      meshoptimizer::meshoptimizer ${CMAKE_DL_LIBS})

# OpenImageIO lives in a module opened on first use (image_oiio.h): a PNG/JPEG render
# never loads its ~260 shared libraries.
add_library(gltf-preview-oiio MODULE image/image_oiio.cpp)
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
  if(codec STREQUAL "draco")
    add_library(gltf-preview-${codec} MODULE gltf/${codec}_module.cpp)
  else()
    add_library(gltf-preview-${codec} MODULE image/${codec}_module.cpp)
  endif()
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
