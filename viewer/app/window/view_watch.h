// Watches files for changes with inotify on their folders: editors often save by writing a
// new file and renaming it over the old one, which a watch on the file itself would miss.
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

namespace gp {

class FileWatcher {
 public:
  FileWatcher();
  ~FileWatcher();
  FileWatcher(const FileWatcher&) = delete;
  FileWatcher& operator=(const FileWatcher&) = delete;

  // Replaces the watched set with `files` (their folders are watched). False + `err` when
  // inotify is unavailable or a folder cannot be watched; the other folders stay watched.
  bool watch(const std::vector<std::string>& files, std::string* err);

  // Drains the pending events without blocking. True when one of them wrote, created,
  // renamed onto, removed or renamed away one of the watched files.
  bool changed();

 private:
  int fd_ = -1;
  std::map<int, std::string> folders_;  // watch descriptor -> folder
  std::set<std::pair<std::string, std::string>> files_;  // (folder, file name)
};

}  // namespace gp
