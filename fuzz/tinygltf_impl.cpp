// The tinygltf implementation for the fuzz harness only: Debian's tiny_gltf.h compiled
// here, instrumented, in place of the packaged (uninstrumented) libtinygltf.so. Its
// default image callbacks need stb (static here); the loader replaces the image loader
// and never writes, so they are linked, not run.
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define TINYGLTF_IMPLEMENTATION
#pragma clang diagnostic ignored "-Wunused-function"
#include <tiny_gltf.h>
