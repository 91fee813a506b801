// Atomic outputs (docs/scale.md): every image, report and manifest is written to a temporary
// file in its destination folder and renamed into place, so that a reader (a file manager's
// thumbnail cache, the next batch) sees the old file or the new one, never a partial one.
// Temporary files are named ".gltf-preview-tmp-{host}-{pid}-{name}"; removeStaleTemporaries
// removes those whose writer is gone.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace gp {

// Where to write `dest`: its temporary file, or `dest` itself where it exists and is not a
// regular file (a device such as /dev/full, a FIFO), which is never renamed over. A symbolic
// link is followed: the temporary file goes beside its target, which the rename replaces.
// `owner_pid` is the process that will rename it (0: this one).
struct AtomicTarget {
  std::string dest;  // the file readers see (a link's target where dest is a link)
  std::string write;  // the path to write: a temporary file, or dest itself
  bool direct() const { return write == dest; }
};
AtomicTarget atomicTarget(const std::string& dest, int owner_pid = 0);

// Renames a finished temporary file into place. A direct target is left as it is. False +
// `err` (naming dest and the reason) when the rename fails; the temporary file is removed.
bool commitAtomic(const AtomicTarget& t, std::string* err);

// Removes the temporary file of `t` (a failed or abandoned write); nothing for a direct one.
void abandonAtomic(const AtomicTarget& t);

// Writes `bytes` to `path` through a temporary file and a rename. False + `err` (naming the
// path and the reason) on failure, leaving whatever was at `path` before.
bool writeFileAtomic(const std::string& path, const std::string& bytes, std::string* err);

// Whether `name` (a file name, no folder) is one of our temporary files; `host` and `pid` get
// its writer.
bool parseTemporaryName(const std::string& name, std::string* host, int* pid);

// Removes, in `dir` (not below), the temporary files of writers that are gone: those of
// this host whose process no longer exists, and those of other hosts not modified for
// `foreign_age_s` seconds (a shared folder: their process cannot be asked). Returns the
// paths removed.
std::vector<std::string> removeStaleTemporaries(const std::string& dir, double foreign_age_s = 3600.0);

// This machine's host name ("localhost" when it has none), as temporary names carry it.
std::string hostName();

}  // namespace gp
