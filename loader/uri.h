// A glTF URI's percent-decoding (RFC 3986 "%XX"; '+' stays '+'), for the code outside the
// loader that finds the files a scene names (the window's reload watch, the batch manifest).
// The loader itself follows tinygltf's decoding (fs_confine.h).
#pragma once

#include <cctype>
#include <string>

namespace gp {

inline std::string percentDecode(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
      out.push_back(char(std::stoi(s.substr(i + 1, 2), nullptr, 16)));
      i += 2;
    } else {
      out.push_back(s[i]);
    }
  }
  return out;
}

}  // namespace gp
