#include "window/view_watch.h"

#include <sys/inotify.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace fs = std::filesystem;

namespace gp {

FileWatcher::FileWatcher()
    : fd_(inotify_init1(IN_NONBLOCK | IN_CLOEXEC)) {}

FileWatcher::~FileWatcher() {
  if (fd_ >= 0) close(fd_);
}

bool FileWatcher::watch(const std::vector<std::string>& files, std::string* err) {
  if (fd_ < 0) {
    *err = std::string("inotify is unavailable: ") + std::strerror(errno);
    return false;
  }
  for (const auto& [wd, folder] : folders_) inotify_rm_watch(fd_, wd);
  folders_.clear();
  files_.clear();
  // Events of the old watches may still be queued; they name descriptors no longer in folders_.
  bool ok = true;
  std::set<std::string> wanted;
  for (const auto& f : files) {
    const fs::path p = fs::absolute(f).lexically_normal();
    files_.insert({p.parent_path().string(), p.filename().string()});
    wanted.insert(p.parent_path().string());
  }
  for (const auto& folder : wanted) {
    const int wd = inotify_add_watch(fd_, folder.c_str(),
                                     IN_CLOSE_WRITE | IN_MOVED_TO | IN_MOVED_FROM | IN_CREATE | IN_DELETE);
    if (wd < 0) {
      *err = "cannot watch " + folder + ": " + std::strerror(errno);
      ok = false;
      continue;
    }
    folders_[wd] = folder;
  }
  return ok;
}

bool FileWatcher::changed() {
  if (fd_ < 0) return false;
  bool hit = false;
  alignas(inotify_event) char buffer[8192];
  for (;;) {
    const ssize_t n = read(fd_, buffer, sizeof buffer);
    if (n <= 0) break;  // EAGAIN: nothing more queued
    for (ssize_t off = 0; off < n;) {
      const auto* ev = reinterpret_cast<const inotify_event*>(buffer + off);
      off += ssize_t(sizeof(inotify_event) + ev->len);
      auto folder = folders_.find(ev->wd);
      if (folder == folders_.end() || ev->len == 0) continue;
      if (files_.count({folder->second, std::string(ev->name)})) hit = true;
    }
  }
  return hit;
}

}  // namespace gp
