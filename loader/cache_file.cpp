#include "cache_file.h"

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <unistd.h>

namespace gp {
namespace fs = std::filesystem;

bool writeCacheFile(const std::string& path, const char magic[8], const std::function<void(std::ostream&)>& body) {
  std::error_code ec;
  fs::create_directories(fs::path(path).parent_path(), ec);
  const std::string tmp = path + ".tmp" + std::to_string(uint64_t(::getpid()));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return false;
    out.write(magic, 8);
    body(out);
    if (!out) {
      out.close();
      fs::remove(tmp, ec);
      return false;
    }
  }
  fs::rename(tmp, path, ec);
  if (ec) fs::remove(tmp, ec);
  return !ec;
}

bool writeCacheFile(const std::string& path, const char magic[8], const void* data, size_t bytes) {
  return writeCacheFile(path, magic,
                        [&](std::ostream& out) { out.write(static_cast<const char*>(data), std::streamsize(bytes)); });
}

bool readCacheFile(const std::string& path, const char magic[8], const std::function<bool(std::istream&)>& body) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  char m[8];
  if (!in.read(m, 8) || std::memcmp(m, magic, 8) != 0) return false;
  if (!body(in)) return false;
  return in.peek() == std::char_traits<char>::eof();
}

bool readCacheFile(const std::string& path, const char magic[8], void* data, size_t bytes) {
  return readCacheFile(path, magic, [&](std::istream& in) {
    return bool(in.read(static_cast<char*>(data), std::streamsize(bytes)));
  });
}

}  // namespace gp
