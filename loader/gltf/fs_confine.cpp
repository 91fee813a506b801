#include "gltf/fs_confine.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace gp::detail {
namespace {

// A limit in the unit --limit takes it in, or in bytes when it is not whole megabytes.
std::string megabytes(uint64_t bytes) {
  return bytes % (uint64_t(1) << 20) == 0 ? std::to_string(bytes >> 20) + " MB" : std::to_string(bytes) + " bytes";
}

// A scheme is `ALPHA *( ALPHA / DIGIT / "+" / "-" / "." ) ":"` (RFC 3986); data: never
// reaches these callbacks because tinygltf decodes it itself.
bool hasScheme(const std::string& rel, std::string* scheme) {
  if (rel.empty() || !std::isalpha(static_cast<unsigned char>(rel[0]))) return false;
  for (size_t i = 1; i < rel.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(rel[i]);
    if (c == ':') {
      *scheme = rel.substr(0, i + 1);
      return true;
    }
    if (!std::isalnum(c) && c != '+' && c != '-' && c != '.') return false;
  }
  return false;
}

// Lexically, does a relative path climb above its start ("a/../../b")?
bool climbsOut(const std::string& rel) {
  int depth = 0;
  size_t start = 0;
  while (start <= rel.size()) {
    size_t end = rel.find('/', start);
    if (end == std::string::npos) end = rel.size();
    const std::string seg = rel.substr(start, end - start);
    if (seg == "..") {
      if (--depth < 0) return true;
    } else if (!seg.empty() && seg != ".") {
      ++depth;
    }
    start = end + 1;
  }
  return false;
}

// Resolves `path` (which tinygltf joined as base + "/" + uri) to a canonical regular
// file inside the confinement; "" + `reason` when refused. `rel` gets the URI part.
std::string resolve(const FsConfine& c, const std::string& path, std::string* rel,
                    std::string* reason) {
  const std::string prefix = c.base + "/";
  if (path.compare(0, prefix.size(), prefix) != 0) {
    // tinygltf's FindFile also tries the working directory ("./uri"): never allowed.
    *reason = "is outside the asset's folder";
    return "";
  }
  *rel = path.substr(prefix.size());
  if (rel->empty()) {
    *reason = "is empty";
    return "";
  }
  if (rel->find('\0') != std::string::npos) {
    *reason = "contains a NUL byte";
    return "";
  }
  if ((*rel)[0] == '/') {
    *reason = "is an absolute path; only paths relative to the asset's folder are read";
    return "";
  }
  std::string scheme;
  if (hasScheme(*rel, &scheme)) {
    *reason = "uses the scheme '" + scheme + "'; only data: URIs and relative paths are read";
    return "";
  }
  if (rel->find('\\') != std::string::npos) {
    *reason = "contains a backslash; URIs use '/'";
    return "";
  }
  if (climbsOut(*rel)) {
    *reason = "climbs out of the asset's folder with '..'";
    return "";
  }
  if (c.memory) {
    const auto it = c.memory->find(*rel);
    if (it == c.memory->end()) {
      *reason = "names no existing file";
      return "";
    }
    if (uint64_t(it->second.size()) > c.max_file_bytes) {
      *reason = "is " + std::to_string(it->second.size()) + " bytes, over the buffer limit of " +
                megabytes(c.max_file_bytes) + " (raise it with --limit buffer=MB)";
      return "";
    }
    return *rel;
  }
  char resolved[PATH_MAX];
  if (!realpath(path.c_str(), resolved)) {
    *reason = errno == ENOENT ? "names no existing file" : std::string("cannot be resolved (") + std::strerror(errno) + ")";
    return "";
  }
  const std::string canonical = resolved;
  if (canonical.compare(0, prefix.size(), prefix) != 0) {
    *reason = "resolves through a symbolic link to a file outside the asset's folder";
    return "";
  }
  struct stat st;
  if (stat(canonical.c_str(), &st) != 0) {
    *reason = std::string("cannot be read (") + std::strerror(errno) + ")";
    return "";
  }
  if (S_ISDIR(st.st_mode)) {
    *reason = "names a folder, not a file";
    return "";
  }
  if (!S_ISREG(st.st_mode)) {
    *reason = "names a device, FIFO or socket, not a regular file";
    return "";
  }
  if (uint64_t(st.st_size) > c.max_file_bytes) {
    *reason = "is " + std::to_string(uint64_t(st.st_size)) + " bytes, over the buffer limit of " +
              megabytes(c.max_file_bytes) + " (raise it with --limit buffer=MB)";
    return "";
  }
  return canonical;
}

bool fileExists(const std::string& path, void* user) {
  auto* c = static_cast<FsConfine*>(user);
  std::string rel, reason;
  if (!resolve(*c, path, &rel, &reason).empty()) return true;
  // Keep the first reason per URI: the working-directory retry says less.
  if (!rel.empty() || reason != "is outside the asset's folder") c->refusals.emplace(rel, reason);
  return false;
}

// Identity: tinygltf's default expands '~' and environment variables (wordexp).
std::string expandFilePath(const std::string& path, void*) { return path; }

bool readWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                   void* user) {
  auto* c = static_cast<FsConfine*>(user);
  std::string rel, reason;
  // Resolved again: the file may have changed since FileExists.
  const std::string canonical = resolve(*c, path, &rel, &reason);
  if (canonical.empty()) {
    c->refusals.emplace(rel, reason);
    if (err) *err = "'" + rel + "' " + reason;
    return false;
  }
  if (c->memory) {
    *out = c->memory->at(canonical);
    return true;
  }
  std::string e;
  if (!readRegularFile(canonical, c->max_file_bytes, "buffer", out, &e)) {
    c->refusals.emplace(rel, "could not be read (" + e + ")");
    if (err) *err = e;
    return false;
  }
  return true;
}

bool writeWholeFile(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err = "the loader never writes files";
  return false;
}

}  // namespace

tinygltf::FsCallbacks confinedCallbacks(FsConfine* confine) {
  tinygltf::FsCallbacks cb;
  cb.FileExists = fileExists;
  cb.ExpandFilePath = expandFilePath;
  cb.ReadWholeFile = readWholeFile;
  cb.WriteWholeFile = writeWholeFile;
  cb.user_data = confine;
  return cb;
}

std::string tinygltfUriDecode(const std::string& uri) {
  auto hex = [](unsigned char ch) -> unsigned char {
    if (ch >= '0' && ch <= '9') return ch - '0';
    if (ch >= 'a' && ch <= 'f') return ch - 'a' + 10;
    if (ch >= 'A' && ch <= 'F') return ch - 'A' + 10;
    return 0;
  };
  std::string out;
  for (size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '+') {
      out += ' ';
    } else if (uri[i] == '%' && uri.size() > i + 2) {
      out += char((hex(uri[i + 1]) << 4) | hex(uri[i + 2]));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

std::string printable(const std::string& s) {
  std::string out;
  for (unsigned char c : s) {
    if (c >= 0x20 && c != 0x7f) {
      out += char(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  return out;
}

bool readRegularFile(const std::string& path, uint64_t max_bytes, const char* limit_name,
                     std::vector<unsigned char>* out, std::string* err) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer; fstat then refuses it.
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK);
  if (fd < 0) {
    *err = path + ": cannot open the file (" + std::strerror(errno) + ")";
    return false;
  }
  struct stat st;
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    close(fd);
    *err = path + ": not a regular file";
    return false;
  }
  if (uint64_t(st.st_size) > max_bytes) {
    close(fd);
    *err = path + ": the file is " + std::to_string(uint64_t(st.st_size)) + " bytes, over the " +
           limit_name + " limit of " + megabytes(max_bytes) + " (raise it with --limit " +
           limit_name + "=MB)";
    return false;
  }
  out->resize(size_t(st.st_size));
  size_t done = 0;
  while (done < out->size()) {
    const ssize_t n = read(fd, out->data() + done, out->size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    done += size_t(n);
  }
  close(fd);
  if (done != out->size()) {
    *err = path + ": cannot read the file (it changed while being read)";
    return false;
  }
  return true;
}

}  // namespace gp::detail
