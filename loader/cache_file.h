// The files of the on-disk caches (prefiltered levels, the BRDF table, SH9 irradiance): eight
// bytes of magic, then the body. No GL.
#pragma once

#include <cstddef>
#include <functional>
#include <iosfwd>
#include <string>

namespace gp {

// Writes `magic` and then what `body` writes to a temporary file beside `path` (its folder is
// created) and renames it to `path`, so that a concurrent reader never sees half a file.
// False, and no file left behind, when it cannot be written.
bool writeCacheFile(const std::string& path, const char magic[8], const std::function<void(std::ostream&)>& body);
bool writeCacheFile(const std::string& path, const char magic[8], const void* data, size_t bytes);

// True when `path` starts with `magic`, `body` reads the rest and returns true, and nothing
// is left after what it read.
bool readCacheFile(const std::string& path, const char magic[8], const std::function<bool(std::istream&)>& body);
// Exactly `bytes` after the magic.
bool readCacheFile(const std::string& path, const char magic[8], void* data, size_t bytes);

}  // namespace gp
