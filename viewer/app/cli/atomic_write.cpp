#include "cli/atomic_write.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace gp {
namespace fs = std::filesystem;

namespace {

// ".gltf-preview-tmp-{host}-{pid}-{name}": the name keeps its extension, which picks the
// image format, and a name without one gives a temporary name without one.
constexpr const char* kTag = ".gltf-preview-tmp-";

// The host in a temporary name: [A-Za-z0-9_] only ('-' separates, '.' would start an
// extension).
std::string safeHost() {
  std::string h = hostName();
  for (char& c : h)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) c = '_';
  return h;
}

}  // namespace

std::string hostName() {
  char buf[256] = {0};
  if (gethostname(buf, sizeof buf - 1) != 0 || buf[0] == '\0') return "localhost";
  return buf;
}

AtomicTarget atomicTarget(const std::string& dest, int owner_pid) {
  AtomicTarget t;
  t.dest = dest;
  std::error_code ec;
  const fs::file_status link = fs::symlink_status(dest, ec);
  if (!ec && fs::is_symlink(link)) {
    const fs::path target = fs::weakly_canonical(fs::path(dest), ec);
    if (!ec) t.dest = target.string();
  }
  const fs::file_status st = fs::status(t.dest, ec);
  if (!ec && fs::exists(st) && !fs::is_regular_file(st)) {
    t.write = t.dest;  // a device, FIFO or folder: written (or refused) as it is
    return t;
  }
  const fs::path p(t.dest);
  const std::string name = kTag + safeHost() + "-" + std::to_string(owner_pid > 0 ? owner_pid : int(getpid())) +
                           "-" + p.filename().string();
  t.write = (p.parent_path() / name).string();
  return t;
}

bool commitAtomic(const AtomicTarget& t, std::string* err) {
  if (t.direct()) return true;
  if (std::rename(t.write.c_str(), t.dest.c_str()) != 0) {
    *err = t.dest + ": cannot write the image (" + std::strerror(errno) + ")";
    ::unlink(t.write.c_str());
    return false;
  }
  return true;
}

void abandonAtomic(const AtomicTarget& t) {
  if (!t.direct()) ::unlink(t.write.c_str());
}

bool writeFileAtomic(const std::string& path, const std::string& bytes, std::string* err) {
  const AtomicTarget t = atomicTarget(path);
  const int fd = ::open(t.write.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) {
    *err = path + ": cannot write (" + std::strerror(errno) + ")";
    return false;
  }
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      *err = path + ": cannot write (" + std::strerror(n < 0 ? errno : ENOSPC) + ")";
      ::close(fd);
      abandonAtomic(t);
      return false;
    }
    done += size_t(n);
  }
  if (::close(fd) != 0) {
    *err = path + ": cannot write (" + std::strerror(errno) + ")";
    abandonAtomic(t);
    return false;
  }
  if (!t.direct() && std::rename(t.write.c_str(), t.dest.c_str()) != 0) {
    *err = path + ": cannot write (" + std::strerror(errno) + ")";
    abandonAtomic(t);
    return false;
  }
  return true;
}

bool parseTemporaryName(const std::string& name, std::string* host, int* pid) {
  const size_t tag = std::strlen(kTag);
  if (name.compare(0, tag, kTag) != 0) return false;
  const size_t dash = name.find('-', tag);
  if (dash == std::string::npos || dash == tag) return false;
  const size_t end = name.find('-', dash + 1);
  if (end == std::string::npos || end == dash + 1 || end + 1 == name.size()) return false;
  const std::string digits = name.substr(dash + 1, end - dash - 1);
  if (digits.size() > 9) return false;
  for (char c : digits)
    if (c < '0' || c > '9') return false;
  *host = name.substr(tag, dash - tag);
  *pid = std::stoi(digits);
  return *pid > 0;
}

std::vector<std::string> removeStaleTemporaries(const std::string& dir, double foreign_age_s) {
  std::vector<std::string> removed;
  std::error_code ec;
  const std::string here = safeHost();
  const auto now = fs::file_time_type::clock::now();
  for (fs::directory_iterator it(dir.empty() ? "." : dir, ec), end; !ec && it != end; it.increment(ec)) {
    std::string host;
    int pid = 0;
    if (!parseTemporaryName(it->path().filename().string(), &host, &pid)) continue;
    std::error_code fe;
    if (!it->is_regular_file(fe)) continue;
    bool stale = false;
    if (host == here) {
      stale = pid != int(getpid()) && ::kill(pid_t(pid), 0) != 0 && errno == ESRCH;
    } else {
      const auto mtime = fs::last_write_time(it->path(), fe);
      stale = !fe && std::chrono::duration<double>(now - mtime).count() > foreign_age_s;
    }
    if (stale && fs::remove(it->path(), fe)) removed.push_back(it->path().string());
  }
  return removed;
}

}  // namespace gp
