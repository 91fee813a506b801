cmake_minimum_required(VERSION 3.25)
project(gltf-preview VERSION 0.1.0 LANGUAGES C CXX)
# compile_commands.json: tests/boundaries checks which files are built without GL.
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

option(GP_BUILD_TESTS "Build the test suite" ON)
option(GP_BUILD_VIEWER "Build the GLFW window executable" ON)
option(GP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

set(GP_WARNINGS -Wall -Wextra)
if(GP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
find_package(TinyGLTF REQUIRED)
find_package(glm REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
# pkg-config, not OpenImageIOConfig.cmake: Debian's config names /usr/include/opencv4,
# which exists only with libopencv-dev installed.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
# The worker's seccomp filter (viewer/app/cli/sandbox.cpp).
pkg_check_modules(SECCOMP REQUIRED IMPORTED_TARGET libseccomp)
find_program(GLAD_EXECUTABLE glad REQUIRED)
# The light image path (loader/image/image_png.cpp, image_jpeg.cpp): libpng and libjpeg-turbo.
find_package(PNG REQUIRED)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)
pkg_check_modules(DEFLATE REQUIRED IMPORTED_TARGET libdeflate)
# The compression extensions (docs/limits.md): meshopt linked (one 108 KB library), Draco and
# WebP only in their modules, opened for files that use them.
find_package(meshoptimizer REQUIRED)
pkg_check_modules(DRACO REQUIRED IMPORTED_TARGET draco)
pkg_check_modules(WEBP REQUIRED IMPORTED_TARGET libwebp)

add_subdirectory(loader)
add_subdirectory(shaders)
add_subdirectory(viewer)
add_subdirectory(samples)
if(GP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# Further components (bench/, fuzz/) each keep their own CMakeLists.txt.
foreach(dir bench fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
