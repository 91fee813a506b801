/* A shared object with 1 MiB of RELRO that the dynamic loader relocates on one page only:
 * one pointer at the start of a constant that holds a pointer (so it lies in .data.rel.ro)
 * and is otherwise zero. Without the prefault module only that page is copied on write. */
struct Big {
  const char* name;
  char rest[1 << 20];
};
__attribute__((visibility("default"))) const struct Big gp_prefault_big = {"relocated", {0}};
