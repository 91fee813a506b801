// Batch rendering: input expansion, worker processes for -j N, the --report JSON.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace gp {

// Expands each input: a folder gives its .gltf/.glb files (recursively, sorted), a list
// file (@FILE, or a name ending in .txt or .list) its lines (one path per line, relative to
// the list's folder; blank lines and lines starting with # skipped), anything else itself.
// False + `err` when a folder or list cannot be read.
// `keys`, when given, gets each input's path relative to its root, the key of --shard: the
// path below the folder for a folder's files, the line for a list's, the argument itself
// (lexically normalised) for a file named on the command line; '/' separated.
bool expandInputs(const std::vector<std::string>& inputs, std::vector<std::string>* out, std::string* err,
                  std::vector<std::string>* keys = nullptr);

struct FileRecord {
  size_t index = 0;
  std::string input;
  std::string output;
  int exit_code = 0;
  double ms = 0.0;
  int worker = 0;  // which worker process rendered it (0 without -j)
  bool skipped = false;  // --skip-unchanged: its output was up to date, nothing rendered
  std::string manifest;  // --skip-unchanged: its manifest entry as JSON ("" when none)
  // What the file cost its worker, -1 when unknown (a supervised worker per file): --env
  // environments decoded, cube maps uploaded, shader variants compiled. A worker sharing
  // one --env decodes and uploads it for its first file only.
  int environment_decodes = -1, environment_uploads = -1, shader_variants_compiled = -1;
};

// Runs work(i) for i in [0, count) in `jobs` worker processes forked now, before any GL
// context exists in this process; worker k takes the indices i with i % jobs == k, in order,
// and reuses its own context. `done` sees each record as it arrives (for progress). A worker
// that dies leaves its unfinished files with exit code 3. Returns the records by index.
std::vector<FileRecord> runWorkers(int jobs, size_t count, const std::function<FileRecord(size_t)>& work,
                                   const std::function<void(const FileRecord&)>& done);

// The --report document: per-file status ("ok", "skipped" or "failed") and timings, and a
// summary with the counts rendered, skipped and failed and the --shard ("" without).
std::string reportJson(const std::vector<FileRecord>& records, double total_ms, int jobs, int exit_code,
                       const std::string& shard = "");

}  // namespace gp
