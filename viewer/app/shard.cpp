#include "shard.h"

#include <charconv>

namespace gp {

std::string Shard::text() const {
  return active() ? std::to_string(index) + "/" + std::to_string(count) : std::string();
}

std::string parseShard(const std::string& value, Shard* shard) {
  const std::string usage = "--shard needs K/N with 0 <= K < N (e.g. 0/4), not '" + value + "'";
  const size_t slash = value.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 == value.size()) return usage;
  auto number = [](const std::string& s, int* out) {
    if (s.empty() || s.size() > 7) return false;
    for (char c : s)
      if (c < '0' || c > '9') return false;
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
    return ec == std::errc() && p == s.data() + s.size();
  };
  int k = 0, n = 0;
  if (!number(value.substr(0, slash), &k) || !number(value.substr(slash + 1), &n)) return usage;
  if (n < 1 || n > 1000000 || k >= n) return usage;
  shard->index = k;
  shard->count = n;
  return "";
}

uint64_t stableHash(const std::string& bytes) {
  uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

bool inShard(const std::string& key, const Shard& shard) {
  if (!shard.active()) return true;
  return stableHash(key) % uint64_t(shard.count) == uint64_t(shard.index);
}

std::vector<size_t> shardIndices(const std::vector<std::string>& keys, const Shard& shard) {
  std::vector<size_t> out;
  for (size_t i = 0; i < keys.size(); ++i)
    if (inShard(keys[i], shard)) out.push_back(i);
  return out;
}

}  // namespace gp
