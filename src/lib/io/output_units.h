/* output_units.h (issue 21): the unit names a transaction's CSV writers put in their headers,
 * as set by setae_output_set_units (io.h). Private to src/lib/io. */
#ifndef SETAE_OUTPUT_UNITS_H
#define SETAE_OUTPUT_UNITS_H

#include <stdio.h>

#include "setae/io.h"

enum { SETAE_UNIT_LENGTH, SETAE_UNIT_FORCE, SETAE_UNIT_TIME };
/* The name of unit `which`, or NULL when the units are unnamed. */
const char *setae_output_unit(const setae_output *o, int which);

/* A CSV header from its columns: each column's unit code appended in brackets when the units
 * are named ('L' length, 'F' force, 'T' time, 'S' stress force/length^2, 0 none); names holds
 * the column names. u: the three names (NULL: unnamed). Returns 0 or EOF. */
static inline int setae_csv_header(FILE *f, const char *const u[3], size_t n,
                                   const char *const names[], const char codes[]) {
  for (size_t i = 0; i < n; i++) {
    if (fprintf(f, "%s%s", i ? "," : "", names[i]) < 0) return EOF;
    if (!u[0] || !codes[i]) continue;
    int bad = 0;
    switch (codes[i]) {
    case 'L': bad = fprintf(f, "[%s]", u[0]) < 0; break;
    case 'F': bad = fprintf(f, "[%s]", u[1]) < 0; break;
    case 'T': bad = fprintf(f, "[%s]", u[2]) < 0; break;
    case 'S': bad = fprintf(f, "[%s/%s^2]", u[1], u[0]) < 0; break;
    default: break;
    }
    if (bad) return EOF;
  }
  return fputs("\n", f) == EOF ? EOF : 0;
}

#endif
