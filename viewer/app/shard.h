// --shard K/N: a batch task's share of the inputs, chosen by a stable hash of each input's
// path relative to its root (docs/scale.md). Adding or removing files never moves the others.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace gp {

struct Shard {
  int index = 0;  // K, 0 <= K < N
  int count = 0;  // N; 0 = no --shard (every input)
  bool active() const { return count > 0; }
  // "K/N", "" without --shard.
  std::string text() const;
};

// Parses "K/N" (decimal, 0 <= K < N <= 1000000). "" on success, else the usage error.
std::string parseShard(const std::string& value, Shard* shard);

// 64-bit FNV-1a of the bytes: the same on every machine and in every build.
uint64_t stableHash(const std::string& bytes);

// Whether the input whose relative path (its key, see expandInputs) is `key` belongs to
// `shard`: stableHash(key) % N == K. Every input belongs to an inactive shard.
bool inShard(const std::string& key, const Shard& shard);

// The indices of `keys` that belong to `shard`, in order.
std::vector<size_t> shardIndices(const std::vector<std::string>& keys, const Shard& shard);

}  // namespace gp
