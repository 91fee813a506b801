# libFuzzer harnesses, one per layer (docs/fuzzing.md): fuzz_container (the GLB and JSON
# pre-scan), fuzz_loader (the whole loader, in memory) and fuzz_image (probe and decode).
# Built only with clang and -DGP_FUZZ=ON (fuzz/run_fuzz.sh does both in its own build
# folder); the normal gcc build skips this folder.
option(GP_FUZZ "Build the libFuzzer harnesses (clang only)" OFF)
if(NOT GP_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(STATUS "GP_FUZZ needs clang (CMAKE_CXX_COMPILER=clang++); the fuzz harnesses are not built")
  return()
endif()

# The packaged libtinygltf.so is not instrumented: the harnesses compile Debian's
# tiny_gltf.h themselves, with the loader's own sources, all under the sanitizers, in one
# static library that each harness links.
get_target_property(GP_FUZZ_LOADER_SOURCES gp_loader SOURCES)
list(TRANSFORM GP_FUZZ_LOADER_SOURCES PREPEND ${CMAKE_SOURCE_DIR}/loader/)
set(GP_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
add_library(gp_fuzz_loader_lib STATIC tinygltf_impl.cpp ${GP_FUZZ_LOADER_SOURCES})
target_include_directories(gp_fuzz_loader_lib PUBLIC ${CMAKE_SOURCE_DIR}/loader)
target_compile_options(gp_fuzz_loader_lib PUBLIC ${GP_FUZZ_FLAGS} PRIVATE -fsanitize=fuzzer-no-link)
target_link_options(gp_fuzz_loader_lib PUBLIC ${GP_FUZZ_FLAGS})
# Without stb in every translation unit that includes tiny_gltf.h (the loader sets its own
# image callback and never writes).
target_compile_definitions(gp_fuzz_loader_lib PUBLIC GLM_FORCE_XYZW_ONLY TINYGLTF_NO_STB_IMAGE
                           TINYGLTF_NO_STB_IMAGE_WRITE)
# libmeshoptimizer and libdeflate (the PNG writer's compressor) are linked as in the product;
# Draco and WebP decode in their modules (GP_DRACO_MODULE, GP_WEBP_MODULE: run_fuzz.sh),
# opened as in the product.
target_link_libraries(gp_fuzz_loader_lib PUBLIC glm::glm PNG::PNG PkgConfig::TURBOJPEG PkgConfig::DEFLATE
                      meshoptimizer::meshoptimizer ${CMAKE_DL_LIBS})
target_compile_definitions(gp_fuzz_loader_lib PRIVATE GP_MODULE_BUILD_DIR="${CMAKE_BINARY_DIR}/viewer")

foreach(harness container loader image)
  add_executable(gp_fuzz_${harness} fuzz_${harness}.cpp)
  target_compile_options(gp_fuzz_${harness} PRIVATE -fsanitize=fuzzer)
  target_link_options(gp_fuzz_${harness} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(gp_fuzz_${harness} PRIVATE GP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_link_libraries(gp_fuzz_${harness} PRIVATE gp_fuzz_loader_lib)
endforeach()
