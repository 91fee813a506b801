// Internal to loader/ (includes tiny_gltf.h): the file-system callbacks handed to
// tinygltf, which confine every URI of an asset to the asset's own folder.
#pragma once

#include <tiny_gltf.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace gp::detail {

struct FsConfine {
  std::string base;  // canonical (realpath) folder of the asset, no trailing '/'
  uint64_t max_file_bytes = 0;  // cap on each file read through a URI
  // Why a URI was refused, keyed by the percent-decoded URI tinygltf asked for.
  std::map<std::string, std::string> refusals;
  // When set, URIs resolve in these files (relative path -> bytes) instead of the folder,
  // after the same lexical checks and cap (loadSceneFromMemory: the fuzz harness, tests).
  const std::map<std::string, std::vector<unsigned char>>* memory = nullptr;
};

// Callbacks whose user data is `confine` (which must outlive the load): a path
// resolves only to a regular file inside confine->base after resolving symbolic
// links; absolute paths, '..' escapes, NUL bytes, URI schemes, directories, device
// files and files over the cap are refused, the reason kept in confine->refusals.
// Writing is always refused.
tinygltf::FsCallbacks confinedCallbacks(FsConfine* confine);

// The percent-decoding tinygltf applies to a URI before it asks for the file
// (its dlib::urldecode: "%XX" and '+' as a space), to find a URI's refusal.
std::string tinygltfUriDecode(const std::string& uri);

// `s` with control bytes (a NUL from "%00", a newline) written as \xNN, for messages.
std::string printable(const std::string& s);

// Reads a whole regular file of at most `max_bytes` bytes, checking its size with
// fstat before reading. False + `err` (a sentence naming `path`) otherwise.
bool readRegularFile(const std::string& path, uint64_t max_bytes, const char* limit_name,
                     std::vector<unsigned char>* out, std::string* err);

}  // namespace gp::detail
