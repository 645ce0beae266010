/* A booby-trapped media component: a file named libaerial_media.so that libaerial must never
 * load (it sits in the working directory, or under a relative path from it). Its constructor
 * writes the file $AERIAL_TEST_TRAP_MARKER, so a test sees whether the loader ran it. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

__attribute__((constructor)) static void aerial_test_trap_sprung(void) {
  const char* marker = getenv("AERIAL_TEST_TRAP_MARKER");
  FILE* f = marker ? fopen(marker, "w") : NULL;
  if (f) {
    fputs("the trap module was loaded\n", f);
    fclose(f);
  }
}

__attribute__((visibility("default"))) const void* aerial_media_module(uint32_t version) {
  (void)version;
  return NULL;
}
