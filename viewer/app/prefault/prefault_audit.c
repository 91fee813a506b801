/* gltf-preview-prefault.so: an rtld-audit module (LD_AUDIT, see rtld-audit(7)) that the tool
 * names when it starts itself again (viewer/app/malloc_tunables.h). The dynamic loader calls
 * la_objopen for each shared object it has mapped and not yet relocated; for its RELRO
 * region (PT_GNU_RELRO, the pointers the loader is about to relocate, then made read-only)
 * this asks the kernel for every page at once, writable (MADV_POPULATE_WRITE, Linux 5.14),
 * instead of taking a copy-on-write fault per page during the relocation. libLLVM's 8.5 MB
 * of RELRO, under libOSMesa, is about 2 100 such faults in every process
 * (docs/performance.md). It reads only the first page of a mapped object, after mincore()
 * says the page is there, and changes nothing the loader does: a call that fails (an older
 * kernel, an object laid out otherwise) leaves the faults to happen as before. */
#define _GNU_SOURCE
#include <elf.h>
#include <link.h>
#include <stdint.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#ifndef MADV_POPULATE_WRITE
#define MADV_POPULATE_WRITE 23
#endif

__attribute__((visibility("default"))) unsigned int la_version(unsigned int version) { return version; }

__attribute__((visibility("default"))) unsigned int la_objopen(struct link_map* map, Lmid_t lmid, uintptr_t* cookie) {
  (void)lmid;
  (void)cookie;
  const uintptr_t page = 4096, base = map->l_addr;
  if (base == 0 || (base & (page - 1)) != 0) return 0; /* the main program, or not at its header */
  unsigned char resident;
  if (mincore((void*)base, page, &resident) != 0) return 0; /* nothing mapped there */
  const ElfW(Ehdr)* eh = (const ElfW(Ehdr)*)base;
  if (memcmp(eh->e_ident, ELFMAG, SELFMAG) != 0 || eh->e_phentsize != sizeof(ElfW(Phdr)) ||
      eh->e_phoff + (uintptr_t)eh->e_phnum * sizeof(ElfW(Phdr)) > page)
    return 0;
  const ElfW(Phdr)* ph = (const ElfW(Phdr)*)(base + eh->e_phoff);
  for (int i = 0; i < eh->e_phnum; ++i) {
    if (ph[i].p_type != PT_GNU_RELRO) continue;
    const uintptr_t start = (base + ph[i].p_vaddr) & ~(page - 1), end = base + ph[i].p_vaddr + ph[i].p_memsz;
    madvise((void*)start, end - start, MADV_POPULATE_WRITE);
  }
  return 0; /* no symbol binding is audited */
}
