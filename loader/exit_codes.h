// The exit codes of the command line (cli.md), defined once for every front end (render,
// thumbnail, info, compare, the window), the supervisor, the batch and the loader's LoadStatus.
#pragma once

namespace gp::exit_code {

constexpr int kOk = 0;
constexpr int kUsage = 1;  // unknown option, bad value
constexpr int kInput = 2;  // unreadable, invalid, or over a limit
constexpr int kGl = 3;  // GL, context or backend failure; a crashed worker; a sandbox violation
constexpr int kMismatch = 4;  // --reference or compare mismatch
constexpr int kUnsupported = 5;  // a required extension, a feature the tool does not render
constexpr int kTimeout = 6;  // --timeout ran out
constexpr int kWrite = 7;  // the output could not be written

// A batch exits with its most severe code, most severe first.
constexpr int kSeverityOrder[] = {kGl, kTimeout, kWrite, kInput, kUnsupported, kMismatch, kOk};

// How severe `code` is: higher is worse; codes outside cli.md's table count as kOk.
constexpr int severity(int code) {
  constexpr int n = int(sizeof kSeverityOrder / sizeof kSeverityOrder[0]);
  for (int i = 0; i < n; ++i)
    if (kSeverityOrder[i] == code) return n - 1 - i;
  return 0;
}

// The more severe of two exit codes (the first on a tie).
constexpr int worse(int a, int b) { return severity(b) > severity(a) ? b : a; }

}  // namespace gp::exit_code
