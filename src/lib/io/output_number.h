/* output_number.h (issue 21): numbers in the CSV outputs written so that they read back in
 * exactly: the shortest of %.15g, %.16g and %.17g that strtod returns to the same double (%.17g
 * always does), so 0.05 stays "0.05" and no digit is lost. Private to src/lib/io. */
#ifndef SETAE_OUTPUT_NUMBER_H
#define SETAE_OUTPUT_NUMBER_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define SETAE_NUM_CHARS 32

/* v as the shortest round-trip text in buf (SETAE_NUM_CHARS); returns buf. NaN: "nan". */
static inline const char *setae_num(char buf[SETAE_NUM_CHARS], double v) {
  if (!isfinite(v)) {
    snprintf(buf, SETAE_NUM_CHARS, "%g", v);
    return buf;
  }
  for (int p = 15; p < 17; p++) {
    snprintf(buf, SETAE_NUM_CHARS, "%.*g", p, v);
    if (strtod(buf, NULL) == v) return buf;
  }
  snprintf(buf, SETAE_NUM_CHARS, "%.17g", v);
  return buf;
}

#endif
