// glibc's malloc tuned for a short render that allocates large blocks (docs/performance.md,
// "Page faults" and "Malloc tunables"): about half of a textured render's time here was the
// kernel's page faults and the zeroing of fresh memory under llvmpipe's texture storage, the
// framebuffers and the decoded images. glibc reads GLIBC_TUNABLES only when a process starts,
// so the tool starts itself once more with these added, each only where GLIBC_TUNABLES does
// not name it already (the user's choice stands):
//   glibc.malloc.hugetlb=1            large blocks and the heap on transparent huge pages
//                                     (only where the kernel offers them, and not where
//                                     freed memory goes back to the host: see
//                                     freePageReporting below);
//   glibc.malloc.mmap_threshold=32 MiB blocks up to 32 MiB from the heap, not each its own
//                                     fresh mapping: a freed image's pages serve the next
//                                     allocation instead of being faulted in and zeroed anew;
//   glibc.malloc.trim_threshold=1 GiB the heap is not given back to the kernel between them;
//   glibc.malloc.arena_max=1          the decode threads' blocks in the same heap as the
//                                     renderer's, so that they are reused across threads.
// The same start also names the prefault module in LD_AUDIT (prefaultAudit() below), which
// has the dynamic loader's relocation of libLLVM and libgallium fault their pages in at once.
#pragma once

#include <optional>
#include <string>

namespace gp {

// The GLIBC_TUNABLES value to start again with (the current one, if any, with the tunables
// above that it lacks added), or nothing when a second start would not help or must not
// happen: GP_MALLOC_TUNABLES=0 is set; GLIBC_TUNABLES names every one of them already (the
// user's choice, or this process is the second start); a sanitizer or valgrind owns malloc.
std::optional<std::string> mallocTunables();

// The LD_AUDIT value to start again with: the path of gltf-preview-prefault.so
// (viewer/app/prefault/prefault_audit.c; GP_PREFAULT_MODULE names another), or nothing when
// GP_PREFAULT=0 is set, LD_AUDIT is set already (the user's choice), a sanitizer or valgrind
// runs, or the module is not found.
std::optional<std::string> prefaultAudit();
// Whether a virtio balloon under `virtio_devices` (/sys/bus/virtio/devices) reports free
// memory to its host (VIRTIO_BALLOON_F_REPORTING taken by a bound driver). There a free 2 MiB
// block goes back to the host within seconds, and a huge page is such a block: its first
// touch after an idle moment traps to the host, and a render on huge pages took 0.12 s instead
// of 0.07 s (the worksheet) and 0.34 s instead of 0.18 s (the heavy thumbnail), against 0.09
// and 0.23 s on 4 KiB pages either way (docs/performance.md, "Huge pages and free page
// reporting"). No hugetlb then.
bool freePageReporting(const std::string& virtio_devices);
inline constexpr const char* kVirtioDevices = "/sys/bus/virtio/devices";

// Whether this process runs with the prefault module in LD_AUDIT, for --timings.
bool prefaultInUse();

// Whether this process runs with glibc.malloc.hugetlb=1, and the GLIBC_TUNABLES it runs with
// ("" when none), for --timings.
bool mallocOnHugePages();
std::string mallocTunablesInUse();

// Whether a sanitizer owns malloc and the process's end (an ASan/TSan/MSan build): no second
// start then, and the process ends through exit() so that LeakSanitizer runs.
bool sanitizedBuild();

// Sets GLIBC_TUNABLES to mallocTunables(), and LD_AUDIT to prefaultAudit() when it gives one,
// for a program started next (the window, started by `gltf-preview view`) or this one again;
// false (nothing set) when mallocTunables() gives no value.
bool setRestartEnvironment();

// Starts this program again (/proc/self/exe, the same arguments) with setRestartEnvironment()'s
// variables, when it sets them; returns when it does not, or when the start fails (the
// process then goes on with the environment as it was).
void restartWithMallocTunables(char** argv);

}  // namespace gp
