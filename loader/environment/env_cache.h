// The environments of --env that a worker has decoded, kept for the next file of a batch
// (docs/performance.md): a shared environment is decoded, prefiltered and uploaded once per
// worker. No GL.
#pragma once

#include <map>
#include <string>

#include "scene.h"

namespace gp {

class EnvironmentCache {
 public:
  // The key of --env `env` at --env-size `env_size`: the canonical path, and the name, size
  // and modification time (ns) of each file of a folder or of the panorama file; "" when
  // something cannot be read (then nothing is cached).
  static std::string keyOf(const std::string& env, int env_size);

  // The environment decoded under `key`, nullptr when none (or `key` is "").
  const Environment* find(const std::string& key) const;
  // Keeps a copy of `env` (its key set to `key`) unless `key` is "".
  void put(const std::string& key, const Environment& env);
  // Adds to the environment kept under env.key what preparing `env` for a file added to it
  // (environment_prep.h: the prefiltered levels, the irradiance coefficients) where the kept
  // one lacks it, for the next file of the batch: the faces are not copied again, nor what is
  // kept already. Nothing when env.key is "" or not kept here.
  void keepPrepared(const Environment& env);
  // How many environments were decoded and put here.
  int decodes() const { return decodes_; }
  // How many copies were made into the cache: an environment by put, prefiltered levels or
  // coefficients by keepPrepared.
  int copies() const { return copies_; }

 private:
  std::map<std::string, Environment> entries_;
  int decodes_ = 0;
  int copies_ = 0;
};

}  // namespace gp
