#include "cli/batch.h"

#include "exit_codes.h"

#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "extension.h"

namespace gp {
namespace fs = std::filesystem;

namespace {

bool sceneFile(const fs::path& p) {
  const std::string e = lowerExtension(p);
  return e == ".gltf" || e == ".glb";
}

bool listFile(const std::string& s) {
  if (!s.empty() && s[0] == '@') return true;
  const std::string e = fs::path(s).extension().string();
  return e == ".txt" || e == ".list";
}

}  // namespace

bool expandInputs(const std::vector<std::string>& inputs, std::vector<std::string>* out, std::string* err,
                  std::vector<std::string>* keys) {
  std::vector<std::string> own_keys;
  if (!keys) keys = &own_keys;
  for (const std::string& in : inputs) {
    std::error_code ec;
    if (listFile(in)) {
      const std::string path = in[0] == '@' ? in.substr(1) : in;
      std::ifstream f(path);
      if (!f) {
        *err = path + ": cannot read the list of scenes";
        return false;
      }
      const fs::path base = fs::path(path).parent_path();
      std::string line;
      while (std::getline(f, line)) {
        while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
        if (line.empty() || line[0] == '#') continue;
        out->push_back(fs::path(line).is_absolute() ? line : (base / line).string());
        keys->push_back(fs::path(line).lexically_normal().generic_string());
      }
    } else if (fs::is_directory(in, ec)) {
      std::vector<std::string> found;
      for (fs::recursive_directory_iterator it(in, fs::directory_options::skip_permission_denied, ec), end;
           !ec && it != end; it.increment(ec))
        if (it->is_regular_file(ec) && sceneFile(it->path())) found.push_back(it->path().string());
      if (ec) {
        *err = in + ": cannot read the folder (" + ec.message() + ")";
        return false;
      }
      std::sort(found.begin(), found.end());
      out->insert(out->end(), found.begin(), found.end());
      for (const std::string& f : found) keys->push_back(fs::path(f).lexically_relative(in).generic_string());
    } else {
      out->push_back(in);
      keys->push_back(fs::path(in).lexically_normal().generic_string());
    }
  }
  return true;
}

namespace {

std::string recordLine(const FileRecord& r) {
  nlohmann::json j = {{"index", r.index}, {"code", r.exit_code}, {"ms", r.ms}, {"output", r.output}};
  if (r.skipped) j["skipped"] = true;
  if (!r.manifest.empty()) j["manifest"] = r.manifest;
  j["env_decodes"] = r.environment_decodes;
  j["env_uploads"] = r.environment_uploads;
  j["variants"] = r.shader_variants_compiled;
  return j.dump() + "\n";
}

}  // namespace

std::vector<FileRecord> runWorkers(int jobs, size_t count, const std::function<FileRecord(size_t)>& work,
                                   const std::function<void(const FileRecord&)>& done) {
  std::vector<FileRecord> records(count);
  std::vector<bool> have(count, false);
  struct Worker {
    pid_t pid;
    int fd;
    std::string pending;
  };
  std::vector<Worker> workers;
  std::fflush(nullptr);
  for (int k = 0; k < jobs && size_t(k) < count; ++k) {
    int fds[2];
    if (pipe(fds) != 0) break;
    const pid_t pid = fork();
    if (pid == 0) {
      close(fds[0]);
      for (size_t i = size_t(k); i < count; i += size_t(jobs)) {
        FileRecord r = work(i);
        const std::string line = recordLine(r);
        // Each worker has a pipe of its own: a record longer than PIPE_BUF (a manifest entry
        // of a scene with many files) arrives in pieces that the reader joins.
        size_t sent = 0;
        while (sent < line.size()) {
          const ssize_t n = write(fds[1], line.data() + sent, line.size() - sent);
          if (n < 0 && errno == EINTR) continue;
          if (n <= 0) break;
          sent += size_t(n);
        }
        if (sent < line.size()) break;
      }
      std::fflush(nullptr);
      _exit(0);
    }
    close(fds[1]);
    if (pid < 0) {
      close(fds[0]);
      break;
    }
    workers.push_back({pid, fds[0], ""});
  }
  std::vector<pollfd> polls;
  for (const auto& w : workers) polls.push_back({w.fd, POLLIN, 0});
  size_t open = workers.size();
  while (open > 0) {
    if (poll(polls.data(), polls.size(), -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (size_t k = 0; k < workers.size(); ++k) {
      if (polls[k].fd < 0 || !(polls[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      char buf[4096];
      const ssize_t n = read(polls[k].fd, buf, sizeof buf);
      if (n <= 0) {
        close(polls[k].fd);
        polls[k].fd = -1;
        --open;
        continue;
      }
      workers[k].pending.append(buf, size_t(n));
      size_t nl;
      while ((nl = workers[k].pending.find('\n')) != std::string::npos) {
        const auto j = nlohmann::json::parse(workers[k].pending.substr(0, nl), nullptr, false);
        workers[k].pending.erase(0, nl + 1);
        if (j.is_discarded()) continue;
        const size_t i = j.value("index", count);
        if (i >= count) continue;
        FileRecord& r = records[i];
        r.index = i;
        r.exit_code = j.value("code", 3);
        r.ms = j.value("ms", 0.0);
        r.output = j.value("output", "");
        r.skipped = j.value("skipped", false);
        r.manifest = j.value("manifest", "");
        r.environment_decodes = j.value("env_decodes", -1);
        r.environment_uploads = j.value("env_uploads", -1);
        r.shader_variants_compiled = j.value("variants", -1);
        r.worker = int(k) + 1;
        have[i] = true;
        done(r);
      }
    }
  }
  for (const auto& w : workers) waitpid(w.pid, nullptr, 0);
  for (size_t i = 0; i < count; ++i)
    if (!have[i]) {
      records[i].index = i;
      records[i].exit_code = exit_code::kGl;  // the worker died before it reported this file
      records[i].worker = int(i % size_t(std::max(jobs, 1))) + 1;
      done(records[i]);
    }
  return records;
}

std::string reportJson(const std::vector<FileRecord>& records, double total_ms, int jobs, int exit_code,
                       const std::string& shard) {
  nlohmann::json files = nlohmann::json::array();
  int failed = 0, skipped = 0;
  for (const auto& r : records) {
    if (r.exit_code != 0) ++failed;
    else if (r.skipped) ++skipped;
    const char* status = r.exit_code != 0 ? "failed" : r.skipped ? "skipped"
                                                                 : "ok";
    nlohmann::json f = {{"input", r.input}, {"output", r.output}, {"status", status}, {"exit_code", r.exit_code}, {"ms", r.ms}, {"worker", r.worker}};
    if (r.environment_decodes >= 0) f["environment_decodes"] = r.environment_decodes;
    if (r.environment_uploads >= 0) f["environment_uploads"] = r.environment_uploads;
    if (r.shader_variants_compiled >= 0) f["shader_variants_compiled"] = r.shader_variants_compiled;
    files.push_back(f);
  }
  nlohmann::json doc = {{"files", files},
                        {"summary",
                         {{"files", records.size()},
                          {"rendered", int(records.size()) - failed - skipped},
                          {"skipped", skipped},
                          {"failed", failed},
                          {"shard", shard},
                          {"jobs", jobs},
                          {"total_ms", total_ms},
                          {"files_per_second", total_ms > 0 ? 1000.0 * double(records.size()) / total_ms : 0.0},
                          {"exit_code", exit_code}}}};
  return doc.dump(2) + "\n";
}

}  // namespace gp
