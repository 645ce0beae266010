/* Compiled with -std=c99 -Wall -Wextra -Werror -pedantic: the public header is strict C99. */
#include "aerial/aerial.h"

int aerial_header_c99_probe(void);
int aerial_header_c99_probe(void) {
  aerial_atmosphere a;
  a.struct_size = (uint32_t)sizeof a;
  return (int)a.struct_size + (int)AERIAL_ABI_VERSION;
}
