// Large allocations on transparent huge pages (docs/performance.md, "Page faults"): about half
// of a textured render's time here was llvmpipe zeroing new texture storage and the kernel's
// 4 KiB page faults under it. glibc's malloc advises the kernel to back its heap and large
// blocks with 2 MiB pages when GLIBC_TUNABLES holds glibc.malloc.hugetlb=1, which glibc reads
// only when a process starts: so the tool starts itself once more with it set.
#pragma once

#include <optional>
#include <string>

namespace gp {

// The GLIBC_TUNABLES value to start again with (the current one, if any, with
// glibc.malloc.hugetlb=1 added), or nothing when a second start would not help or must not
// happen: GP_HUGE_PAGES=0 is set; GLIBC_TUNABLES already names glibc.malloc.hugetlb (the
// user's choice, or this process is the second start); the kernel's transparent huge pages
// are off ("[never]" in /sys/kernel/mm/transparent_hugepage/enabled, or no such file); a
// sanitizer or valgrind owns malloc.
std::optional<std::string> hugePageTunables();

// Whether this process runs with glibc.malloc.hugetlb=1 (for --timings).
bool mallocOnHugePages();

// Starts this program again (/proc/self/exe, the same arguments) with hugePageTunables() set,
// when it gives a value; returns when it does not, or when the start fails (the process
// then goes on as it is).
void restartOnHugePages(char** argv);

}  // namespace gp
