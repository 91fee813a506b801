// The tinygltf implementation for the fuzz harnesses only: Debian's tiny_gltf.h compiled
// here, instrumented, in place of the packaged (uninstrumented) libtinygltf.so. Without
// stb: the loader replaces the image loader with its own callback and never writes.
// TINYGLTF_NO_STB_IMAGE and TINYGLTF_NO_STB_IMAGE_WRITE come from fuzz/CMakeLists.txt.
#define TINYGLTF_IMPLEMENTATION
#pragma clang diagnostic ignored "-Wunused-function"
#include <tiny_gltf.h>
