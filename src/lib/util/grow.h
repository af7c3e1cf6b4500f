/* grow.h: amortized growth of a dynamic array (private). */
#ifndef SETAE_GROW_H
#define SETAE_GROW_H

#include <stdint.h>
#include <stdlib.h>

#include "util/fault.h"

/* Room for one more element of size elem in buf, which holds n of *cap: returns buf itself when
 * there is room, else buf reallocated to twice the capacity (256 at first) with *cap updated, or
 * NULL when out of memory or when the size would overflow (buf and *cap are then unchanged and
 * still owned by the caller). */
static inline void *setae_grow(void *buf, size_t *cap, size_t n, size_t elem) {
  if (n < *cap) return buf;
  size_t nc = *cap ? 2 * *cap : 256;
  if (elem == 0 || nc > SIZE_MAX / elem) return NULL;
  void *nb = setae_realloc(buf, nc * elem);
  if (nb) *cap = nc;
  return nb;
}

#endif
