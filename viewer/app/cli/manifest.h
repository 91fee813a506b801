// --skip-unchanged: the manifest of an output folder (docs/scale.md). Per output file, a hash
// of the input file and of every file it references (buffers, images, the --env files), of
// the options that change pixels, and of the output as written; an input whose hashes all
// match what is on disk now is skipped. A batch task with --shard K/N writes its own manifest
// file (.gltf-preview-manifest.shard-K-of-N.json), so that shards writing into one folder at
// once lose no entry; every manifest file of the folder is read.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "options.h"
#include "shard.h"

namespace gp {

// ".gltf-preview-manifest.json", or ".gltf-preview-manifest.shard-K-of-N.json" for a shard.
std::string manifestFileName(const Shard& shard);

// Whether `name` is a manifest file name (either form).
bool isManifestFileName(const std::string& name);

// The files a scene reads: the glTF (or GLB) itself, its external buffers and images
// (percent-decoded URIs relative to its folder; data: URIs are inside the file), and the
// --env file or the files of the --env folder. Each with a hash of its bytes, "missing" for
// one that cannot be read. Never fails: what cannot be parsed is left to the render.
nlohmann::json inputFiles(const std::string& input, const std::string& env);

// A hash (hex) of the options that change pixels, and of the tool's version.
std::string pixelOptionsHash(const Options& o, const std::string& version);

// A hash (hex) of a file's bytes; "missing" where it cannot be read.
std::string fileHash(const std::string& path);

class Manifest {
 public:
  // Reads every manifest file in `dir`. A manifest that cannot be parsed adds one line to
  // `errors` (naming it and what is wrong) and is ignored: its inputs are rendered again.
  // `own` is the file this batch task writes (manifestFileName): its entries are kept by
  // ownEntries() too, so that a run over some of the files keeps the others' entries.
  void load(const std::string& dir, const std::string& own, std::vector<std::string>* errors);

  // The entries of the manifest file `own` of load().
  const std::map<std::string, nlohmann::json>& ownEntries() const { return own_; }

  // Whether `output` (a file name in the folder) is up to date: some manifest has an entry
  // for it with these input files and options, and the output's bytes hash as recorded then.
  bool upToDate(const std::string& output, const nlohmann::json& files, const std::string& options,
                const std::string& output_path) const;

  // The entry recorded for a finished render.
  static nlohmann::json entry(const std::string& input, const nlohmann::json& files, const std::string& options,
                              const std::string& output_path);

  // The entries loaded for `output` (carried over for a skipped file).
  const nlohmann::json* find(const std::string& output, const nlohmann::json& files, const std::string& options,
                             const std::string& output_path) const;

 private:
  std::multimap<std::string, nlohmann::json> entries_;
  std::map<std::string, nlohmann::json> own_;
};

// The manifest document of one batch task: its entries by output file name.
std::string manifestJson(const std::map<std::string, nlohmann::json>& entries, const std::string& version);

}  // namespace gp
