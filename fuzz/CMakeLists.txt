# libFuzzer harness for the loader (docs/fuzzing.md). Built only with clang and
# -DGP_FUZZ=ON (fuzz/run_fuzz.sh does both in its own build folder); the normal gcc
# build skips this folder.
option(GP_FUZZ "Build the libFuzzer harness for the loader (clang only)" OFF)
if(NOT GP_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(STATUS "GP_FUZZ needs clang (CMAKE_CXX_COMPILER=clang++); the fuzz harness is not built")
  return()
endif()

# The packaged libtinygltf.so is not instrumented: the harness compiles Debian's
# tiny_gltf.h itself, with the loader's own sources, all under the sanitizers.
get_target_property(GP_FUZZ_LOADER_SOURCES gp_loader SOURCES)
list(TRANSFORM GP_FUZZ_LOADER_SOURCES PREPEND ${CMAKE_SOURCE_DIR}/loader/)
set(GP_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
add_executable(gp_fuzz_loader fuzz_loader.cpp tinygltf_impl.cpp ${GP_FUZZ_LOADER_SOURCES})
target_include_directories(gp_fuzz_loader PRIVATE ${CMAKE_SOURCE_DIR}/loader)
target_include_directories(gp_fuzz_loader SYSTEM PRIVATE /usr/include/stb)
target_compile_options(gp_fuzz_loader PRIVATE ${GP_FUZZ_FLAGS})
target_link_options(gp_fuzz_loader PRIVATE ${GP_FUZZ_FLAGS})
target_compile_definitions(gp_fuzz_loader PRIVATE GLM_FORCE_XYZW_ONLY GP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(gp_fuzz_loader PRIVATE glm::glm ${CMAKE_DL_LIBS})
