#include "batch.h"

#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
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

bool expandInputs(const std::vector<std::string>& inputs, std::vector<std::string>* out, std::string* err) {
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
    } else {
      out->push_back(in);
    }
  }
  return true;
}

namespace {

std::string recordLine(const FileRecord& r) {
  return nlohmann::json{{"index", r.index}, {"code", r.exit_code}, {"ms", r.ms}, {"output", r.output}}.dump() + "\n";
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
        // A short write to a pipe below PIPE_BUF is atomic; records are far smaller.
        if (write(fds[1], line.data(), line.size()) < 0) break;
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
      records[i].exit_code = 3;  // the worker died before it reported this file
      records[i].worker = int(i % size_t(std::max(jobs, 1))) + 1;
      done(records[i]);
    }
  return records;
}

std::string reportJson(const std::vector<FileRecord>& records, double total_ms, int jobs, int exit_code) {
  nlohmann::json files = nlohmann::json::array();
  int failed = 0;
  for (const auto& r : records) {
    if (r.exit_code != 0) ++failed;
    files.push_back({{"input", r.input}, {"output", r.output}, {"status", r.exit_code == 0 ? "ok" : "failed"},
                     {"exit_code", r.exit_code}, {"ms", r.ms}, {"worker", r.worker}});
  }
  nlohmann::json doc = {{"files", files},
                        {"summary",
                         {{"files", records.size()},
                          {"failed", failed},
                          {"jobs", jobs},
                          {"total_ms", total_ms},
                          {"files_per_second", total_ms > 0 ? 1000.0 * double(records.size()) / total_ms : 0.0},
                          {"exit_code", exit_code}}}};
  return doc.dump(2) + "\n";
}

}  // namespace gp
