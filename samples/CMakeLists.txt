# Sample scenes and the program that generates their procedural textures.
# `cmake --build build --target regenerate-samples` rewrites samples/* and
# tests/data/orientation/* in the source tree (the outputs are committed).

find_package(nlohmann_json 3 REQUIRED)

set(GLTF_PREVIEW_STB_INCLUDE_DIR "/usr/include/stb" CACHE PATH
    "Directory holding stb_image.h, stb_image_write.h and stb_image_resize.h (Debian: libstb-dev)")
if(NOT EXISTS "${GLTF_PREVIEW_STB_INCLUDE_DIR}/stb_image_resize.h")
  message(FATAL_ERROR "stb headers not found in ${GLTF_PREVIEW_STB_INCLUDE_DIR} (install libstb-dev)")
endif()

add_executable(gltf-preview-gen-samples generate_samples.cpp)
target_compile_features(gltf-preview-gen-samples PRIVATE cxx_std_20)
# SYSTEM: the stb implementations compiled into generate_samples.cpp are not ours to warn about.
target_include_directories(gltf-preview-gen-samples SYSTEM PRIVATE "${GLTF_PREVIEW_STB_INCLUDE_DIR}")
# The SH9 projection and the cube-face directions are the tool's own (loader/environment/sh9.h, panorama.h).
target_link_libraries(gltf-preview-gen-samples PRIVATE gp_loader nlohmann_json::nlohmann_json)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(gltf-preview-gen-samples PRIVATE -Wall -Wextra)
endif()

# The source cube map (humus-nissibeach2/nb2_*.jpg, CC BY 3.0) is not in the repository:
# pass its folder to regenerate the samples, e.g. -DGLTF_PREVIEW_ASSETS_DIR=/path/to/assets.
set(GLTF_PREVIEW_ASSETS_DIR "" CACHE PATH "Assets folder (holds humus-nissibeach2/nb2_*.jpg)")

if(GLTF_PREVIEW_ASSETS_DIR)
  add_custom_target(regenerate-samples
    COMMAND gltf-preview-gen-samples
            "${CMAKE_CURRENT_SOURCE_DIR}"
            "${GLTF_PREVIEW_ASSETS_DIR}"
            "${CMAKE_SOURCE_DIR}/tests/data"
    WORKING_DIRECTORY "${CMAKE_SOURCE_DIR}"
    COMMENT "Regenerating samples/ and tests/data/orientation/"
    VERBATIM)
else()
  add_custom_target(regenerate-samples
    COMMAND ${CMAKE_COMMAND} -E echo "regenerate-samples: configure with -DGLTF_PREVIEW_ASSETS_DIR=DIR (the folder holding humus-nissibeach2/)"
    COMMAND ${CMAKE_COMMAND} -E false
    VERBATIM)
endif()
