#include "cli/report_merge.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>

#include <nlohmann/json.hpp>

#include "cli/atomic_write.h"
#include "exit_codes.h"

namespace gp {

namespace {

int usage(const std::string& m) {
  std::cerr << "gltf-preview: " << m << " (see --help)\n";
  return exit_code::kUsage;
}

// A shard's report, or "" + the reason it is not one.
bool readReport(const std::string& path, nlohmann::json* doc, std::string* why) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    *why = "cannot read the shard report (" + std::string(std::strerror(errno)) + ")";
    return false;
  }
  const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  *doc = nlohmann::json::parse(bytes, nullptr, false);
  if (doc->is_discarded()) {
    *why = "the shard report is not valid JSON";
    return false;
  }
  if (!doc->is_object() || !doc->contains("files") || !(*doc)["files"].is_array() || !doc->contains("summary") ||
      !(*doc)["summary"].is_object()) {
    *why = "not a gltf-preview report (it needs \"files\" and \"summary\")";
    return false;
  }
  return true;
}

}  // namespace

int worseExitCode(int a, int b) { return exit_code::worse(a, b); }

int reportCommand(const std::vector<std::string>& args) {
  if (args.empty() || args[0] != "merge") return usage("report needs a subcommand: report merge A.json B.json ... -o ALL.json");
  std::vector<std::string> shards;
  std::string out;
  for (size_t i = 1; i < args.size(); ++i) {
    if (args[i] == "-o" || args[i] == "--output") {
      if (i + 1 >= args.size()) return usage("-o needs a file");
      out = args[++i];
    } else if (args[i].size() > 1 && args[i][0] == '-') {
      return usage("report merge: unknown option '" + args[i] + "'");
    } else {
      shards.push_back(args[i]);
    }
  }
  if (shards.empty()) return usage("report merge needs at least one shard report");
  if (out.empty()) return usage("report merge needs -o ALL.json");

  nlohmann::json files = nlohmann::json::array();
  nlohmann::json missing = nlohmann::json::array();
  nlohmann::json parts = nlohmann::json::array();
  int code = 0, failed = 0, rendered = 0, skipped = 0, jobs = 0, merge_code = 0;
  double total_ms = 0.0, longest_ms = 0.0;
  for (const std::string& path : shards) {
    nlohmann::json doc;
    std::string why;
    if (!readReport(path, &doc, &why)) {
      std::cerr << path << ": " << why << "\n";
      missing.push_back(path);
      merge_code = exit_code::kInput;
      continue;
    }
    const nlohmann::json& s = doc["summary"];
    for (const auto& f : doc["files"]) {
      files.push_back(f);
      const std::string status = f.is_object() ? f.value("status", "") : "";
      if (status == "skipped") ++skipped;
      else if (status == "ok") ++rendered;
      else ++failed;
    }
    const double ms = s.value("total_ms", 0.0);
    total_ms += ms;
    longest_ms = std::max(longest_ms, ms);
    jobs += s.value("jobs", 1);
    code = worseExitCode(code, s.value("exit_code", 0));
    parts.push_back({{"report", path}, {"shard", s.value("shard", "")}, {"files", s.value("files", 0)}, {"exit_code", s.value("exit_code", 0)}, {"total_ms", ms}});
  }
  // A shard that left no report may have rendered nothing: the merge says so in its code.
  code = worseExitCode(code, merge_code);
  nlohmann::json doc = {{"files", files},
                        {"summary",
                         {{"files", files.size()},
                          {"rendered", rendered},
                          {"skipped", skipped},
                          {"failed", failed},
                          {"shards", parts},
                          {"missing", missing},
                          {"jobs", jobs},
                          {"total_ms", total_ms},
                          {"longest_shard_ms", longest_ms},
                          {"exit_code", code}}}};
  std::string err;
  if (!writeFileAtomic(out, doc.dump(2) + "\n", &err)) {
    std::cerr << err << "\n";
    return worseExitCode(merge_code, exit_code::kWrite);
  }
  return merge_code;
}

}  // namespace gp
