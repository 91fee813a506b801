// The light path of the image module: PNG, JPEG and Radiance HDR through stb_image /
// stb_image_write; everything else (EXR, TIFF, comparison) through the OpenImageIO module,
// opened on first use (image_oiio.h).
#include "image.h"

#include <dlfcn.h>
#include <unistd.h>

#include <climits>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>

#include "image_oiio.h"

#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_NO_STDIO
#define STBI_ONLY_PNG
#define STBI_ONLY_JPEG
#define STBI_ONLY_HDR
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#include <stb_image.h>
#include <stb_image_write.h>
#pragma GCC diagnostic pop

namespace gp {
namespace fs = std::filesystem;
namespace {

// Encoded images carry no reliable name, so the format is sniffed from the signature.
const char* formatExtension(const std::vector<uint8_t>& b) {
  auto starts = [&](const char* sig, size_t n) { return b.size() >= n && std::memcmp(b.data(), sig, n) == 0; };
  if (starts("\x89PNG\r\n\x1a\n", 8)) return "png";
  if (starts("\xff\xd8\xff", 3)) return "jpg";
  if (starts("#?RADIANCE", 10) || starts("#?RGBE", 6)) return "hdr";
  if (starts("\x76\x2f\x31\x01", 4)) return "exr";
  return nullptr;
}

bool readWholeFile(const std::string& path, std::vector<uint8_t>* out, std::string* err) {
  std::ifstream in(path, std::ios::binary);
  in.seekg(0, std::ios::end);
  const std::streamoff size = in ? std::streamoff(in.tellg()) : -1;
  if (size < 0) {
    *err = path + ": cannot open the file";
    return false;
  }
  in.seekg(0);
  out->resize(size_t(size));
  if (size > 0 && !in.read(reinterpret_cast<char*>(out->data()), size)) {
    *err = path + ": cannot read the file";
    return false;
  }
  return true;
}

bool light(const char* ext) { return std::strcmp(ext, "exr") != 0; }

std::string lowerExtension(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

}  // namespace

const OiioApi* oiioApi(std::string* err) {
  static const OiioApi* api = nullptr;
  static std::string failure;
  static bool tried = false;
  if (!tried) {
    tried = true;
    std::vector<std::string> candidates;
    if (const char* env = std::getenv("GP_OIIO_MODULE")) candidates.push_back(env);
    char self[PATH_MAX] = {};
    const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    if (n > 0) {
      const fs::path dir = fs::path(std::string(self, size_t(n))).parent_path();
      candidates.push_back((dir / "gltf-preview-oiio.so").string());
      candidates.push_back((dir / ".." / "lib" / "gltf-preview" / "gltf-preview-oiio.so").string());
    }
#ifdef GP_OIIO_MODULE_BUILD_PATH
    candidates.push_back(GP_OIIO_MODULE_BUILD_PATH);
#endif
    for (const auto& c : candidates) {
      void* handle = dlopen(c.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (!handle) {
        failure = dlerror();
        continue;
      }
      using Entry = const OiioApi* (*)();
      auto entry = reinterpret_cast<Entry>(dlsym(handle, "gp_oiio_api"));
      if (entry && entry()->version == kOiioApiVersion) {
        api = entry();
        break;
      }
      failure = c + ": not a gltf-preview OpenImageIO module of this version";
    }
    if (!api && failure.empty()) failure = "gltf-preview-oiio.so not found";
  }
  if (!api && err) *err = "cannot load the OpenImageIO module (" + failure + ")";
  return api;
}

namespace {
// The OpenImageIO module for what the light path lacks; nullptr + `err` (naming `what`).
const OiioApi* heavy(const std::string& what, std::string* err) {
  const OiioApi* api = oiioApi(err);
  if (!api) *err = what + ": " + *err;
  return api;
}
}  // namespace

bool decodeImage(const std::vector<uint8_t>& bytes, const std::string& what, Image* out, std::string* err) {
  const char* ext = formatExtension(bytes);
  if (!ext) {
    *err = what + ": not a PNG, JPEG, HDR or EXR image";
    return false;
  }
  if (!light(ext)) {
    const OiioApi* api = heavy(what, err);
    return api && api->decode(bytes, ext, what, out, err);
  }
  if (bytes.size() > size_t(INT_MAX)) {
    *err = what + ": the image is too large";
    return false;
  }
  int w = 0, h = 0, n = 0;
  const auto* data = bytes.data();
  const int size = int(bytes.size());
  if (!stbi_info_from_memory(data, size, &w, &h, &n)) {
    *err = what + ": cannot decode the " + ext + " image (" + stbi_failure_reason() + ")";
    return false;
  }
  out->width = w;
  out->height = h;
  out->channels = n;
  if (std::strcmp(ext, "hdr") == 0) {
    std::unique_ptr<float, void (*)(void*)> px(stbi_loadf_from_memory(data, size, &w, &h, &n, 0), stbi_image_free);
    if (!px) {
      *err = what + ": cannot decode the hdr image (" + stbi_failure_reason() + ")";
      return false;
    }
    out->pixels8.clear();
    out->pixelsf.assign(px.get(), px.get() + size_t(w) * size_t(h) * size_t(n));
  } else {
    std::unique_ptr<stbi_uc, void (*)(void*)> px(stbi_load_from_memory(data, size, &w, &h, &n, 0), stbi_image_free);
    if (!px) {
      *err = what + ": cannot decode the " + ext + " image (" + stbi_failure_reason() + ")";
      return false;
    }
    out->pixelsf.clear();
    out->pixels8.assign(px.get(), px.get() + size_t(w) * size_t(h) * size_t(n));
  }
  return true;
}

bool decodeImageWithOiio(const std::vector<uint8_t>& bytes, const std::string& what, Image* out, std::string* err) {
  const char* ext = formatExtension(bytes);
  const OiioApi* api = oiioApi(err);
  if (!ext || !api) return false;
  return api->decode(bytes, ext, what, out, err);
}

bool probeImage(const std::vector<uint8_t>& bytes, const std::string& what, ImageProbe* out, std::string* err) {
  const char* ext = formatExtension(bytes);
  if (!ext) {
    *err = what + ": not a PNG, JPEG, HDR or EXR image";
    return false;
  }
  if (!light(ext)) {
    const OiioApi* api = heavy(what, err);
    return api && api->probe(bytes, ext, what, out, err);
  }
  int w = 0, h = 0, n = 0;
  // stbi_info reads the header only; no pixel is decoded here.
  if (bytes.size() > size_t(INT_MAX) || !stbi_info_from_memory(bytes.data(), int(bytes.size()), &w, &h, &n) ||
      w <= 0 || h <= 0) {
    *err = what + ": cannot read the header of the " + ext + " image";
    return false;
  }
  out->width = w;
  out->height = h;
  out->channels = std::min(n, 4);
  out->is_float = std::strcmp(ext, "hdr") == 0;
  return true;
}

bool readImageFile(const std::string& path, Image* out, std::string* err) {
  std::vector<uint8_t> bytes;
  if (!readWholeFile(path, &bytes, err)) return false;
  return decodeImage(bytes, path, out, err);
}

bool writeImage(const std::string& path, int width, int height, int channels, const uint8_t* pixels,
                std::string* err) {
  const std::string ext = lowerExtension(path);
  int ok = -1;
  if (ext == ".png" || ext.empty())
    ok = stbi_write_png(ext.empty() ? (path + ".png").c_str() : path.c_str(), width, height, channels, pixels,
                        width * channels);
  else if (ext == ".jpg" || ext == ".jpeg")
    ok = stbi_write_jpg(path.c_str(), width, height, channels, pixels, 95);
  if (ok == -1) {
    const OiioApi* api = heavy(path, err);
    return api && api->write(path, width, height, channels, pixels, err);
  }
  if (!ok) *err = path + ": cannot write the image";
  return ok != 0;
}

bool compareImageFiles(const std::string& a, const std::string& b, double fail_threshold,
                       const std::string& diff_path, CompareStats* stats, std::string* err) {
  const OiioApi* api = oiioApi(err);
  return api && api->compare(a, b, fail_threshold, diff_path, stats, err);
}

}  // namespace gp
