/* Opens relro_object.so (argv[1]) and prints the Private_Dirty kB of the mapping that holds
 * its 1 MiB RELRO object, from /proc/self/smaps. */
#include <dlfcn.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  void* h = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    fprintf(stderr, "%s\n", dlerror());
    return 2;
  }
  const uintptr_t at = (uintptr_t)dlsym(h, "gp_prefault_big");
  FILE* f = fopen("/proc/self/smaps", "r");
  if (!at || !f) return 2;
  char line[512];
  int inside = 0;
  while (fgets(line, sizeof line, f)) {
    unsigned long lo = 0, hi = 0;
    if (sscanf(line, "%lx-%lx ", &lo, &hi) == 2 && strchr(line, '-') < strchr(line, ' ')) {
      inside = at >= lo && at < hi;
      continue;
    }
    unsigned long kb = 0;
    if (inside && sscanf(line, "Private_Dirty: %lu kB", &kb) == 1) {
      printf("%lu\n", kb);
      return 0;
    }
  }
  return 2;
}
