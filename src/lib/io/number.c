/* number.c: the one number grammar of setae's inputs (scene files and command-line values). */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "setae/io.h"

/* See setae/io.h. The grammar is checked by hand and the value converted by strtod, so that hex
 * floats, "inf", "nan" and "1e" never pass as numbers whatever strtod accepts. */
setae_number_status setae_parse_number(const char *s, double *out) {
  if (!s) return SETAE_NUMBER_MALFORMED;
  const char *b = s;
  while (isspace((unsigned char)*b)) b++;
  const char *e = b + strlen(b);
  while (e > b && isspace((unsigned char)e[-1])) e--;
  const char *p = b;
  if (*p == '+' || *p == '-') p++;
  size_t digits = 0;
  for (; isdigit((unsigned char)*p); p++) digits++;
  if (*p == '.')
    for (p++; isdigit((unsigned char)*p); p++) digits++;
  int grammar = digits > 0;
  if (grammar && (*p == 'e' || *p == 'E')) {
    p++;
    if (*p == '+' || *p == '-') p++;
    if (!isdigit((unsigned char)*p)) grammar = 0;
    while (isdigit((unsigned char)*p)) p++;
  }
  if (p != e) grammar = 0;
  char *end = NULL;
  errno = 0;
  double v = strtod(b, &end);
  int range_error = errno == ERANGE;
  if (b == e || end != e) return SETAE_NUMBER_MALFORMED;
  if (!grammar) return isfinite(v) ? SETAE_NUMBER_MALFORMED : SETAE_NUMBER_NONFINITE;
  if (range_error || !isfinite(v)) return SETAE_NUMBER_NONFINITE;
  if (out) *out = v;
  return SETAE_NUMBER_OK;
}
