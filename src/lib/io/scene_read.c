/* scene_read.c: setae_scene_load, the INI scene-file walk (libinih): lines read, classified and
 * checked, raw values collected with their lines, the shared helpers of the section readers
 * (scene_reader.h), and the FILE:LINE error reporting. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_math.h>
#include <ini.h>

#include "io/scene_load.h"
#include "io/scene_reader.h"
#include "setae/error.h"
#include "setae/io.h"
#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/scene.h"
#include "util/grow.h"
#include "util/lines.h"

/* ---- sections and keys -------------------------------------------------------------------- */

const sr_section_info sr_section_desc[SEC_COUNT] = {
    [SEC_MATERIAL] = {"material", 1}, [SEC_FOUNDATION] = {"foundation", 1},
    [SEC_PUNCH] = {"punch", 1},       [SEC_PROTOCOL] = {"protocol", 1},
    [SEC_ADHESION] = {"adhesion", 1}, [SEC_OUTPUT] = {"output", 1},
    [SEC_SOLVER] = {"solver", 0},
    [SEC_UNITS] = {"units", 0},
};

/* list: the key may continue on indented lines (its value is a comma-separated list). */
const sr_key_info sr_key_desc[K_COUNT] = {
    [K_MODEL] = {SEC_MATERIAL, "model", 0},
    [K_RHO] = {SEC_MATERIAL, "rho", 0},
    [K_TAU] = {SEC_MATERIAL, "tau", 1},
    [K_G] = {SEC_MATERIAL, "g", 1},
    [K_FTYPE] = {SEC_FOUNDATION, "type", 0},
    [K_K_INF] = {SEC_FOUNDATION, "k_inf", 0},
    [K_E_INF] = {SEC_FOUNDATION, "E_inf", 0},
    [K_NU] = {SEC_FOUNDATION, "nu", 0},
    [K_B] = {SEC_FOUNDATION, "b", 0},
    [K_L] = {SEC_FOUNDATION, "l", 0},
    [K_SPACING] = {SEC_FOUNDATION, "spacing", 0},
    [K_LATTICE] = {SEC_FOUNDATION, "lattice", 0},
    [K_LAMBDA_S] = {SEC_FOUNDATION, "lambda_s", 0},
    [K_C0BAR] = {SEC_FOUNDATION, "c0bar", 0},
    [K_BACKING] = {SEC_FOUNDATION, "backing", 0},
    [K_H] = {SEC_FOUNDATION, "H", 0},
    [K_RADIUS] = {SEC_FOUNDATION, "radius", 0},
    [K_SHAPE] = {SEC_PUNCH, "shape", 0},
    [K_R] = {SEC_PUNCH, "R", 0},
    [K_RADIUS_P] = {SEC_PUNCH, "radius_p", 0},
    [K_HALF_ANGLE] = {SEC_PUNCH, "half_angle", 0},
    [K_N_POWER] = {SEC_PUNCH, "n", 0},
    [K_X0] = {SEC_PUNCH, "x0", 0},
    [K_Y0] = {SEC_PUNCH, "y0", 0},
    [K_PTYPE] = {SEC_PROTOCOL, "type", 0},
    [K_CONTROL] = {SEC_PROTOCOL, "control", 0},
    [K_DELTA_MAX] = {SEC_PROTOCOL, "delta_max", 0},
    [K_Q_MAX] = {SEC_PROTOCOL, "Q_max", 0},
    [K_T_HOLD] = {SEC_PROTOCOL, "t_hold", 0},
    [K_V] = {SEC_PROTOCOL, "V", 0},
    [K_POINTS] = {SEC_PROTOCOL, "points", 1},
    [K_LAW] = {SEC_ADHESION, "law", 0},
    [K_DL_MAX] = {SEC_ADHESION, "dl_max", 0},
    [K_P_C] = {SEC_ADHESION, "p_c", 0},
    [K_GC] = {SEC_ADHESION, "Gc", 0},
    [K_B_ADH] = {SEC_ADHESION, "b", 0},
    [K_CHI] = {SEC_ADHESION, "chi", 0},
    [K_P_C_FORCE] = {SEC_ADHESION, "P_c", 0}, /* keys are case-sensitive: P_c is not p_c */
    [K_N] = {SEC_OUTPUT, "n", 0},
    [K_T_STOP] = {SEC_OUTPUT, "t_stop", 0},
    [K_RTOL] = {SEC_SOLVER, "rtol", 0},
    [K_PATCH] = {SEC_FOUNDATION, "patch", 0},
    [K_NX] = {SEC_FOUNDATION, "nx", 0},
    [K_NY] = {SEC_FOUNDATION, "ny", 0},
    [K_TILT_X] = {SEC_PUNCH, "tilt_x", 0},
    [K_TILT_Y] = {SEC_PUNCH, "tilt_y", 0},
    [K_SITES] = {SEC_FOUNDATION, "sites", 0},
    [K_STRENGTH] = {SEC_ADHESION, "strength", 0},
    [K_STRENGTH_M] = {SEC_ADHESION, "m", 0},
    [K_STRENGTH_CV] = {SEC_ADHESION, "cv", 0},
    [K_STRENGTH_SEED] = {SEC_ADHESION, "seed", 0},
    [K_MAT_FILE] = {SEC_MATERIAL, "file", 0},
    [K_MAT_E_INF] = {SEC_MATERIAL, "E_inf", 0},
    [K_MAT_E_0] = {SEC_MATERIAL, "E_0", 0},
    [K_U_LENGTH] = {SEC_UNITS, "length", 0},
    [K_U_FORCE] = {SEC_UNITS, "force", 0},
    [K_U_TIME] = {SEC_UNITS, "time", 0},
    [K_U_STRESS] = {SEC_UNITS, "stress", 0},
    [K_CYCLES] = {SEC_PROTOCOL, "cycles", 0},
    [K_DELTA_MIN] = {SEC_PROTOCOL, "delta_min", 0},
    [K_T_REST] = {SEC_PROTOCOL, "t_rest", 0},
    [K_T_APPROACH] = {SEC_PROTOCOL, "t_approach", 0},
    [K_FREQUENCY] = {SEC_PROTOCOL, "frequency", 0},
    [K_SHARES] = {SEC_PROTOCOL, "shares", 1},
};
/* See scene_reader.h. Every byte below 0x20 and 0x7F becomes \xNN; the copy stops before a
 * character (or escape) that would not fit. Returns the number of characters written. */
size_t sr_escape(char *dst, size_t n, const char *src) {
  if (!dst || n == 0) return 0;
  setae_escape(dst, n, src ? src : ""); /* the one escape of every echoed text (io.h) */
  return strlen(dst);
}

/* See scene_reader.h. The path, the line and the formatted message are each escaped, so the
 * message is one line whatever the input held. */
void sr_fail(load_state *st, int status, int line, const char *fmt, ...) {
  if (st->status != SETAE_OK) return;
  st->status = status;
  if (!st->err || st->errlen == 0) return;
  char where[32], msg[1024];
  if (line >= 0)
    snprintf(where, sizeof where, ":%d: ", line);
  else
    snprintf(where, sizeof where, ": ");
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  size_t n = sr_escape(st->err, st->errlen, st->path);
  n += sr_escape(st->err + n, st->errlen - n, where);
  sr_escape(st->err + n, st->errlen - n, msg);
}

/* Returns p advanced over ASCII whitespace. */
static const char *skip_space(const char *p) {
  while (*p && isspace((unsigned char)*p)) p++;
  return p;
}

/* Copies [b, e) trimmed of whitespace into buf (truncated to buflen - 1 characters). */
void sr_copy_trimmed(char *buf, size_t buflen, const char *b, const char *e) {
  while (b < e && isspace((unsigned char)*b)) b++;
  while (e > b && isspace((unsigned char)e[-1])) e--;
  size_t len = (size_t)(e - b);
  if (len >= buflen) len = buflen - 1;
  memcpy(buf, b, len);
  buf[len] = '\0';
}

/* ---- reader: fgets with line counting, over-long line detection and line classification ---- */

/* Classifies the line the way inih r55 will treat it (comment, continuation, section header or
 * key = value), records section headers and reports lines inih would reject, with their text. */
static void classify(load_state *st, const char *line) {
  const char *s = line;
  if (st->lineno == 1 && (unsigned char)s[0] == 0xEF && (unsigned char)s[1] == 0xBB &&
      (unsigned char)s[2] == 0xBF)
    s += 3;
  const char *first = s;
  s = skip_space(s);
  char text[256];
  sr_copy_trimmed(text, sizeof text, s, s + strlen(s));
  if (*s == '\0') {
    st->kind = LINE_BLANK;
  } else if (*s == ';' || *s == '#') {
    st->kind = LINE_COMMENT;
  } else if (st->key_open && s > first) {
    st->kind = LINE_CONT;
  } else if (*s == '[') {
    st->kind = LINE_SECTION;
    const char *p = s + 1;
    int was_space = 0;
    while (*p && *p != ']' && !(was_space && *p == ';')) {
      was_space = isspace((unsigned char)*p) != 0;
      p++;
    }
    if (*p != ']') {
      sr_fail(st, SETAE_ERR_PARSE, st->lineno, "expected ']' closing the section header, got '%s'",
              text);
      return;
    }
    const char *rest = skip_space(p + 1);
    if (*rest && *rest != ';' && *rest != '#') {
      sr_fail(st, SETAE_ERR_PARSE, st->lineno, "expected nothing but a comment after ']', got '%s'",
              text);
      return;
    }
    size_t len = (size_t)(p - (s + 1));
    int id = -1;
    for (int i = 0; i < SEC_COUNT; i++)
      if (strlen(sr_section_desc[i].name) == len &&
          strncmp(sr_section_desc[i].name, s + 1, len) == 0)
        id = i;
    int shown = len > 64 ? 64 : (int)len;
    if (id < 0) {
      sr_fail(st, SETAE_ERR_PARSE, st->lineno,
              "[%.*s]: unknown section, expected material, foundation, punch, protocol, adhesion, "
              "output, solver or units",
              shown, s + 1);
      return;
    }
    if (st->section_line[id]) {
      sr_fail(st, SETAE_ERR_PARSE, st->lineno, "[%s]: duplicate section (first on line %d)",
              sr_section_desc[id].name, st->section_line[id]);
      return;
    }
    st->section = id;
    st->section_line[id] = st->lineno;
    st->key_open = 0;
    st->last_key = -1;
  } else {
    st->kind = LINE_KEY;
    const char *p = s;
    int was_space = 0;
    while (*p && *p != '=' && *p != ':' && !(was_space && *p == ';')) {
      was_space = isspace((unsigned char)*p) != 0;
      p++;
    }
    if (*p != '=' && *p != ':') {
      sr_fail(st, SETAE_ERR_PARSE, st->lineno,
              "expected 'key = value', '[section]' or a comment, got '%s'", text);
      return;
    }
    st->key_open = 1;
  }
}

_Static_assert(INI_MAX_LINE > SETAE_SCENE_LINE_MAX, "inih's line buffer holds a longest line");

/* The source of an INI parse: the loader state and its line reader (util/lines.h). */
typedef struct {
  load_state *st;
  setae_lines lines;
} scene_source;

/* ini_reader: one physical line from the shared line reader (util/lines.h: byte by byte, so a
 * NUL byte cannot hide the rest of a line from strlen; LF or CR LF stripped; a NUL byte, a
 * control character other than tab (a CR only before LF) and a line longer than the buffer inih
 * gives it (num - 1 = SETAE_SCENE_LINE_MAX characters, the line end not counted) refused instead
 * of letting inih split it silently), then classified. Stops the parse after the first failure. */
static char *reader(char *buf, int num, void *stream) {
  scene_source *src = stream;
  load_state *st = src->st;
  if (st->status != SETAE_OK || num < 2) return NULL;
  size_t max = (size_t)num - 1;
  if (max > SETAE_SCENE_LINE_MAX) max = SETAE_SCENE_LINE_MAX;
  setae_lines_status rc = setae_lines_next(&src->lines, buf, max, NULL);
  st->lineno = src->lines.lineno;
  if (rc == SETAE_LINES_END) return NULL;
  if (rc != SETAE_LINES_OK) {
    char msg[400];
    setae_lines_message(&src->lines, rc, buf, max, msg, sizeof msg);
    sr_fail(st, rc == SETAE_LINES_IO ? SETAE_ERR_IO : SETAE_ERR_PARSE,
            rc == SETAE_LINES_IO ? -1 : st->lineno, "%s", msg);
    return NULL;
  }
  classify(st, buf);
  return st->status == SETAE_OK ? buf : NULL;
}

/* ---- handler: collects raw values with their lines ---------------------------------------- */

/* Appends one segment (a copy of value with inline '#'/';' comments removed) to raw value rv. */
static int append_segment(load_state *st, raw_value *rv, const char *value, int line) {
  segment *seg = setae_grow(rv->seg, &rv->cap, rv->nseg, sizeof *seg);
  if (!seg) {
    sr_fail(st, SETAE_ERR_NOMEM, line, "out of memory");
    return 0;
  }
  rv->seg = seg;
  const char *end = value;
  int was_space = 1;
  while (*end && !(was_space && (*end == ';' || *end == '#'))) {
    was_space = isspace((unsigned char)*end) != 0;
    end++;
  }
  size_t len = (size_t)(end - value);
  char *text = malloc(len + 1);
  if (!text) {
    sr_fail(st, SETAE_ERR_NOMEM, line, "out of memory");
    return 0;
  }
  sr_copy_trimmed(text, len + 1, value, end);
  rv->seg[rv->nseg].text = text;
  rv->seg[rv->nseg].line = line;
  rv->nseg++;
  return 1;
}

/* Writes "a, b or c", the keys of section sec, into buf. */
static void key_list(int sec, char *buf, size_t buflen) {
  int total = 0, done = 0;
  for (int k = 0; k < K_COUNT; k++) total += sr_key_desc[k].section == sec;
  buf[0] = '\0';
  for (int k = 0; k < K_COUNT; k++) {
    if (sr_key_desc[k].section != sec) continue;
    size_t used = strlen(buf);
    const char *sep = done == 0 ? "" : done == total - 1 ? " or " : ", ";
    snprintf(buf + used, buflen - used, "%s%s", sep, sr_key_desc[k].name);
    done++;
  }
}

/* ini_handler: files name = value under the current section; continuation lines are appended
 * to the key they continue. Returns 0 (and records the failure) on an unknown, duplicated or
 * misplaced key. */
static int handler(void *user, const char *section, const char *name, const char *value) {
  load_state *st = user;
  (void)section; /* the reader tracks the section itself, with its line */
  if (st->status != SETAE_OK) return 0;
  int line = st->lineno;
  if (st->section < 0) {
    sr_fail(st, SETAE_ERR_PARSE, line,
            "%s: expected a [section] header before the first key, got '%s'", name, value);
    return 0;
  }
  const char *sec = sr_section_desc[st->section].name;
  if (st->kind == LINE_CONT) {
    int k = st->last_key;
    if (k < 0 || strcmp(sr_key_desc[k].name, name) != 0) {
      sr_fail(st, SETAE_ERR_PARSE, line, "[%s] %s: unexpected continuation line, got '%s'", sec,
              name, value);
      return 0;
    }
    if (!sr_key_desc[k].list) {
      sr_fail(st, SETAE_ERR_PARSE, line,
              "[%s] %s: expected a single line (only lists continue on indented lines), got '%s'",
              sec, name, value);
      return 0;
    }
    return append_segment(st, &st->raw[k], value, line);
  }
  int k = -1;
  for (int i = 0; i < K_COUNT; i++)
    if (sr_key_desc[i].section == st->section && strcmp(sr_key_desc[i].name, name) == 0) k = i;
  if (k < 0) {
    char keys[128];
    key_list(st->section, keys, sizeof keys);
    sr_fail(st, SETAE_ERR_PARSE, line, "[%s] %s: unknown key, expected %s", sec, name, keys);
    return 0;
  }
  if (st->raw[k].line) {
    sr_fail(st, SETAE_ERR_PARSE, line, "[%s] %s: duplicate key (first set on line %d), got '%s'",
            sec, name, st->raw[k].line, value);
    return 0;
  }
  st->raw[k].line = line;
  st->last_key = k;
  return append_segment(st, &st->raw[k], value, line);
}

/* ---- numbers ------------------------------------------------------------------------------ */

/* Text that follows "a number" in messages about a value restricted to r. */
static const char *range_text(range r) {
  switch (r) {
  case RANGE_SCALE: return " in [" SR_XSTR(SETAE_SCALE_MIN) ", " SR_XSTR(SETAE_SCALE_MAX) "]";
  case RANGE_SCALE0:
    return " >= 0: 0 or in [" SR_XSTR(SETAE_SCALE_MIN) ", " SR_XSTR(SETAE_SCALE_MAX) "]";
  case RANGE_WEIGHT: return " in [0, " SR_XSTR(SETAE_SCALE_MAX) "]";
  case RANGE_RHO: return " in [" SR_XSTR(SETAE_SCALE_MIN) ", 1)";
  case RANGE_POISSON: return " in [0, 0.5]";
  case RANGE_RTOL: return " in [1e-14, 1e-2]";
  case RANGE_OFFSET:
    return ": 0 or of magnitude in [" SR_XSTR(SETAE_SCALE_MIN) ", " SR_XSTR(SETAE_SCALE_MAX) "]";
  case RANGE_HALF_ANGLE: return " strictly between 0 and pi/2 (radians)";
  case RANGE_POSITIVE: return " > 0";
  case RANGE_ANY: break;
  }
  return "";
}

/* 1 if v lies in r. */
static int in_range(double v, range r) {
  switch (r) {
  case RANGE_SCALE: return sr_in_scale(v);
  case RANGE_SCALE0: return v == 0 || sr_in_scale(v);
  case RANGE_WEIGHT: return v >= 0 && v <= SETAE_SCALE_MAX;
  case RANGE_RHO: return v >= SETAE_SCALE_MIN && v < 1;
  case RANGE_POISSON: return v >= 0 && v <= 0.5;
  case RANGE_RTOL: return v >= 1e-14 && v <= 1e-2;
  case RANGE_OFFSET: return sr_in_scale0(v);
  case RANGE_HALF_ANGLE: return v > 0 && v < M_PI_2;
  case RANGE_POSITIVE: return v > 0;
  case RANGE_ANY: break;
  }
  return 1;
}

/* Parses text (of key k, on line) as a finite number in r. Returns 1, or 0 after recording
 * SETAE_ERR_PARSE (not a finite number) or SETAE_ERR_INVALID (out of range). */
int sr_number_in(load_state *st, int k, const char *text, int line, range r, double *out) {
  const char *sec = sr_section_desc[sr_key_desc[k].section].name;
  const char *what = range_text(r);
  double v = 0;
  switch (sr_parse_number(text, &v)) {
  case NUM_MALFORMED:
    sr_fail(st, SETAE_ERR_PARSE, line, "[%s] %s: expected a number%s, got '%s'", sec,
            sr_key_desc[k].name, what, text);
    return 0;
  case NUM_NONFINITE:
    sr_fail(st, SETAE_ERR_PARSE, line, "[%s] %s: expected a finite number%s, got '%s'", sec,
            sr_key_desc[k].name, what, text);
    return 0;
  case NUM_OK: break;
  }
  if (!in_range(v, r)) {
    sr_fail(st, SETAE_ERR_INVALID, line, "[%s] %s: expected a number%s, got '%s'", sec,
            sr_key_desc[k].name, what, text);
    return 0;
  }
  *out = v;
  return 1;
}

/* ---- raw value access --------------------------------------------------------------------- */

/* The single-line text of key k (present); 0 and a failure if it continues on further lines. */
const char *sr_scalar_text(load_state *st, int k) {
  const raw_value *rv = &st->raw[k];
  if (rv->nseg > 1) {
    sr_fail(st, SETAE_ERR_PARSE, rv->seg[1].line,
            "[%s] %s: expected a single value on one line, got continuation '%s'",
            sr_section_desc[sr_key_desc[k].section].name, sr_key_desc[k].name, rv->seg[1].text);
    return NULL;
  }
  return rv->seg[0].text;
}

/* Key k as a number in r; the key must be present. */
int sr_scalar_number(load_state *st, int k, range r, double *out) {
  const char *text = sr_scalar_text(st, k);
  return text && sr_number_in(st, k, text, st->raw[k].line, r, out);
}

/* Fails with "missing required key" (at the section header) if key k is absent; `when` names
 * the variant that needs it ("" if always required). Returns 1 if present. */
int sr_require(load_state *st, int k, const char *when) {
  if (st->raw[k].line) return 1;
  int sec = sr_key_desc[k].section;
  sr_fail(st, SETAE_ERR_PARSE, st->section_line[sec], "[%s] %s: missing required key%s",
          sr_section_desc[sec].name, sr_key_desc[k].name, when);
  return 0;
}

/* Fails with "key not used by DISC = VALUE" if key k is present. Returns 1 if absent. */
int sr_forbid(load_state *st, int k, int disc) {
  if (!st->raw[k].line) return 1;
  sr_fail(st, SETAE_ERR_PARSE, st->raw[k].line, "[%s] %s: key not used by %s = %s",
          sr_section_desc[sr_key_desc[k].section].name, sr_key_desc[k].name, sr_key_desc[disc].name,
          st->raw[disc].seg[0].text);
  return 0;
}

/* The key of keys[0..n-1] that is present on the earliest line, or -1 if none is present. */
int sr_first_present(const load_state *st, const int keys[], size_t n) {
  int best = -1;
  for (size_t i = 0; i < n; i++)
    if (st->raw[keys[i]].line && (best < 0 || st->raw[keys[i]].line < st->raw[best].line))
      best = keys[i];
  return best;
}

/* sr_forbid() for the earliest present key of keys[0..n-1]. Returns 1 if none is present. */
int sr_forbid_any(load_state *st, const int keys[], size_t n, int disc) {
  int k = sr_first_present(st, keys, n);
  return k < 0 || sr_forbid(st, k, disc);
}

/* Matches the (present) key k against names[0..count-1]; returns the index, or -1 after a
 * SETAE_ERR_PARSE failure that lists `expected`. */
int sr_choice(load_state *st, int k, const char *const names[], int count, const char *expected) {
  const char *text = sr_scalar_text(st, k);
  if (!text) return -1;
  for (int i = 0; i < count; i++)
    if (strcmp(text, names[i]) == 0) return i;
  sr_fail(st, SETAE_ERR_PARSE, st->raw[k].line, "[%s] %s: expected %s, got '%s'",
          sr_section_desc[sr_key_desc[k].section].name, sr_key_desc[k].name, expected, text);
  return -1;
}

/* Stores the next item (trimmed) in buf with its line and returns 1; returns 0 at the end.
 * A line may end with ',' (or be empty, as in "g =") when the list continues on the next line. */
int sr_list_next(list_iter *it, char *buf, size_t buflen, int *line) {
  while (it->seg < it->rv->nseg) {
    const segment *sg = &it->rv->seg[it->seg];
    const char *b = it->p ? it->p : sg->text;
    const char *comma = strchr(b, ',');
    const char *e = comma ? comma : b + strlen(b);
    if (comma) {
      it->p = comma + 1;
    } else {
      it->seg++;
      it->p = NULL;
    }
    sr_copy_trimmed(buf, buflen, b, e);
    if (!comma && buf[0] == '\0' && it->seg < it->rv->nseg) continue;
    *line = sg->line;
    return 1;
  }
  return 0;
}

/* Appends x to v; 0 and a failure on allocation failure. */
int sr_dvec_push(load_state *st, dvec *v, double x) {
  double *p = setae_grow(v->v, &v->cap, v->n, sizeof *p);
  if (!p) {
    sr_fail(st, SETAE_ERR_NOMEM, -1, "out of memory");
    return 0;
  }
  v->v = p;
  v->v[v->n++] = x;
  return 1;
}

/* List key k (present) as numbers in r, appended to out. */
int sr_number_list(load_state *st, int k, range r, dvec *out) {
  list_iter it = {&st->raw[k], 0, NULL};
  char item[256];
  int line = 0;
  while (sr_list_next(&it, item, sizeof item, &line)) {
    double v = 0;
    if (!sr_number_in(st, k, item, line, r, &v) || !sr_dvec_push(st, out, v)) return 0;
  }
  return 1;
}

/* ---- sections ----------------------------------------------------------------------------- */

/* Fails with "missing required section" at the last line of the file (line 1 if it is empty),
 * where the section could be added, if the header of section sec was not seen. */
int sr_section_present(load_state *st, int sec) {
  if (st->section_line[sec]) return 1;
  if (sr_section_desc[sec].required)
    sr_fail(st, SETAE_ERR_PARSE, st->nlines > 0 ? st->nlines : 1,
            "[%s]: missing required section (expected its header [%s]; the file ends at line %d)",
            sr_section_desc[sec].name, sr_section_desc[sec].name, st->nlines);
  return 0;
}
/* ---- entry points ------------------------------------------------------------------------- */

/* Prepares st to report under the name path (the file name in messages). */
static void begin(load_state *st, const char *path, char *err, size_t errlen) {
  memset(st, 0, sizeof *st);
  st->path = path;
  st->err = err;
  st->errlen = errlen;
  st->status = SETAE_OK;
  st->section = -1;
  st->last_key = -1;
}

/* Reads the source of st (st->f, or st->mem) into st: raw values with their lines. */
static int parse(load_state *st) {
  scene_source src = {st, {0}};
  if (st->f)
    setae_lines_file(&src.lines, st->f);
  else
    setae_lines_mem(&src.lines, st->mem, st->mem_len);
  int rc = ini_parse_stream(reader, &src, handler, st);
  if (st->status == SETAE_OK && rc == -2) sr_fail(st, SETAE_ERR_NOMEM, -1, "out of memory");
  if (st->status == SETAE_OK && rc != 0)
    sr_fail(st, SETAE_ERR_PARSE, rc, "malformed line (rejected by the INI parser)");
  st->nlines = st->lineno;
  return st->status;
}

/* Opens path and parses it into st. 0 on success. */
static int parse_file(load_state *st, const char *path, char *err, size_t errlen) {
  begin(st, path, err, errlen);
  st->f = fopen(path, "r");
  if (!st->f) {
    sr_fail(st, SETAE_ERR_IO, -1, "cannot open: %s", strerror(errno));
    return st->status;
  }
  parse(st);
  fclose(st->f);
  st->f = NULL;
  return st->status;
}

/* Frees what parse and the readers allocated. */
static void finish(load_state *st, scene_values *v) {
  for (int k = 0; k < K_COUNT; k++) {
    for (size_t i = 0; i < st->raw[k].nseg; i++) free(st->raw[k].seg[i].text);
    free(st->raw[k].seg);
  }
  free(v->g.v);
  free(v->taus.v);
  free(v->pt.v);
  free(v->pd.v);
  free(v->pline);
  sr_sites_free(v);
}

/* ---- issue 21: [material] file = PATH ----------------------------------------------------- */

/* The failure of the material file's state fs (message ferr) as the scene's: the file's own
 * FILE:LINE message, with the scene line that named it. */
static void material_file_failed(load_state *st, const load_state *fs, const char *ferr) {
  if (st->status != SETAE_OK) return;
  st->status = fs->status;
  if (!st->err || st->errlen == 0) return;
  char path[400];
  sr_escape(path, sizeof path, st->path);
  snprintf(st->err, st->errlen, "%s (the material file of %s:%d)", ferr, path,
           st->raw[K_MAT_FILE].line);
}

/* 1 if raw values a and b hold the same text, line by line */
static int same_text(const raw_value *a, const raw_value *b) {
  if (a->nseg != b->nseg) return 0;
  for (size_t i = 0; i < a->nseg; i++)
    if (strcmp(a->seg[i].text, b->seg[i].text)) return 0;
  return 1;
}

/* Converts the times of fv (the file's units fu) and its modulus to the scene's units; checks the
 * combination. 0 after a failure. */
static int convert_material(load_state *st, load_state *fs, const sr_units *fu, scene_values *fv,
                            const sr_units *su) {
  int line = st->raw[K_MAT_FILE].line;
  if (fu->named != su->named) {
    if (su->named)
      sr_fail(st, SETAE_ERR_INVALID, line,
              "[material] file: expected a material file with a [units] section (time, and "
              "stress for E_inf) since the scene names its units ([units] on line %d), got '%s' "
              "without one",
              st->section_line[SEC_UNITS], fs->path);
    else
      sr_fail(st, SETAE_ERR_INVALID, line,
              "[material] file: '%s' names its units ([units] on its line %d), so the scene must "
              "name its own: expected a [units] section (length, force, time) in the scene",
              fs->path, fs->section_line[SEC_UNITS]);
    return 0;
  }
  if (!su->named) return 1;
  double ct = fu->time / su->time;
  for (size_t i = 0; i < fv->taus.n; i++) fv->taus.v[i] *= ct;
  fv->tau *= ct;
  int bad = 0;
  for (size_t i = 0; i < fv->taus.n; i++) bad |= !sr_in_scale(fv->taus.v[i]);
  if (!fv->prony) bad |= !sr_in_scale(fv->tau);
  if (bad) {
    sr_fail(st, SETAE_ERR_INVALID, line,
            "[material] file: the times of '%s' (tau on its line %d) in the scene's %s leave "
            "[" SR_MIN ", " SR_MAX "]",
            fs->path, fs->raw[K_TAU].line, su->time_name);
    return 0;
  }
  if (fv->mat_E_inf > 0) {
    if (!(fu->stress > 0)) {
      sr_fail(fs, SETAE_ERR_PARSE, fs->section_line[SEC_UNITS],
              "[units] stress: missing required key for E_inf (or length and force)");
      return 0;
    }
    fv->mat_E_inf *= fu->stress / su->stress;
    if (!sr_in_scale(fv->mat_E_inf)) {
      sr_fail(st, SETAE_ERR_INVALID, line,
              "[material] file: E_inf of '%s' in the scene's %s is %g, outside [" SR_MIN
              ", " SR_MAX "]",
              fs->path, su->stress_name, fv->mat_E_inf);
      return 0;
    }
  }
  return 1;
}

/* The scene's own [material] keys beside file: each must be in the file, with the same text. */
static int scene_keys_agree(load_state *st, const load_state *fs) {
  for (int k = 0; k < K_COUNT; k++) {
    if (k == K_MAT_FILE || sr_key_desc[k].section != SEC_MATERIAL || !st->raw[k].line) continue;
    if (!fs->raw[k].line) {
      sr_fail(st, SETAE_ERR_PARSE, st->raw[k].line,
              "[material] %s: not set by the material file '%s' (file = on line %d): with file "
              "= the material comes from that file; set %s there",
              sr_key_desc[k].name, fs->path, st->raw[K_MAT_FILE].line, sr_key_desc[k].name);
      return 0;
    }
    if (!same_text(&st->raw[k], &fs->raw[k])) {
      sr_fail(st, SETAE_ERR_INVALID, st->raw[k].line,
              "[material] %s: '%s' differs from '%s' at %s:%d (the material file, file = on "
              "line %d): a key set in both must be identical",
              sr_key_desc[k].name, st->raw[k].seg[0].text, fs->raw[k].seg[0].text, fs->path,
              fs->raw[k].line, st->raw[K_MAT_FILE].line);
      return 0;
    }
  }
  return 1;
}

/* See scene_reader.h. */
int sr_read_material_file(load_state *st, scene_values *v) {
  const char *name = sr_scalar_text(st, K_MAT_FILE);
  if (!name) return 0;
  int line = st->raw[K_MAT_FILE].line;
  if (!name[0]) {
    sr_fail(st, SETAE_ERR_PARSE, line, "[material] file: expected a file name, got ''");
    return 0;
  }
  const char *slash = strrchr(st->path, '/');
  size_t dir = name[0] == '/' || !slash ? 0 : (size_t)(slash - st->path) + 1;
  char *path = malloc(dir + strlen(name) + 1);
  if (!path) {
    sr_fail(st, SETAE_ERR_NOMEM, line, "out of memory");
    return 0;
  }
  memcpy(path, st->path, dir);
  strcpy(path + dir, name);
  load_state fs;
  scene_values fv;
  memset(&fv, 0, sizeof fv);
  char ferr[1024] = "";
  begin(&fs, path, ferr, sizeof ferr);
  fs.f = fopen(path, "r");
  int ok = 0;
  if (!fs.f) {
    sr_fail(st, SETAE_ERR_IO, line, "[material] file: cannot open '%s': %s", path,
            strerror(errno));
  } else {
    parse(&fs);
    fclose(fs.f);
    fs.f = NULL;
    sr_units fu;
    if (fs.status == SETAE_OK && fs.raw[K_MAT_FILE].line)
      sr_fail(&fs, SETAE_ERR_PARSE, fs.raw[K_MAT_FILE].line,
              "[material] file: expected the material itself (model, rho or g, tau, E_inf): a "
              "material file may not name another material file");
    if (fs.status == SETAE_OK && sr_read_units(&fs, 0, &fu) && sr_read_material(&fs, &fv)) {
      setae_material *m = NULL;
      int rc = fv.prony ? setae_material_create_prony(fv.g.n, fv.g.v, fv.taus.v, &m)
                        : setae_material_create_standard_solid(fv.rho, fv.tau, &m);
      setae_material_free(&m);
      if (sr_material_ok(&fs, &fv, rc) && scene_keys_agree(st, &fs) &&
          convert_material(st, &fs, &fu, &fv, &v->units)) {
        ok = 1;
        v->prony = fv.prony;
        v->rho = fv.rho;
        v->tau = fv.tau;
        dvec t = v->g;
        v->g = fv.g;
        fv.g = t;
        t = v->taus;
        v->taus = fv.taus;
        fv.taus = t;
        if (fv.mat_E_inf > 0) {
          v->mat_E_inf = fv.mat_E_inf;
          v->mat_E_line = line;
          memcpy(v->mat_E_where, fv.mat_E_where, sizeof v->mat_E_where);
        }
      }
    }
    if (!ok && fs.status != SETAE_OK) material_file_failed(st, &fs, ferr);
  }
  finish(&fs, &fv);
  free(path);
  return ok && st->status == SETAE_OK;
}

/* The section readers and the build, on a parsed st. */
static void read_scene(load_state *st, setae_scene **out) {
  scene_values v;
  memset(&v, 0, sizeof v);
  if (st->status == SETAE_OK && sr_read_units(st, 1, &v.units) && sr_read_material(st, &v) &&
      sr_material_modulus(st, &v) && sr_read_foundation(st, &v) &&
      sr_read_punch(st, &v) && sr_read_protocol(st, &v) && sr_read_adhesion(st, &v) &&
      sr_read_output(st, &v) && sr_read_solver(st, &v))
    sr_build(st, &v, out);
  if (*out && v.units.named &&
      setae_scene_set_units(*out, v.units.length_name, v.units.force_name, v.units.time_name)) {
    setae_scene_free(out); /* the names come from the tables: cannot happen */
    sr_fail(st, SETAE_ERR_INVALID, st->section_line[SEC_UNITS], "[units]: cannot name the units");
  }
  finish(st, &v);
}

int setae_scene_load(const char *path, setae_scene **out, char *err, size_t errlen) {
  if (err && errlen) err[0] = '\0';
  if (out) *out = NULL;
  if (!path || !out) {
    if (err && errlen) snprintf(err, errlen, "setae_scene_load: path and out must not be NULL");
    return SETAE_ERR_INVALID;
  }
  load_state st;
  if (parse_file(&st, path, err, errlen) == SETAE_OK)
    read_scene(&st, out);
  else
    finish(&st, &(scene_values){0});
  return st.status;
}

int setae_scene_load_mem(const char *name, const void *data, size_t len, setae_scene **out,
                         char *err, size_t errlen) {
  if (err && errlen) err[0] = '\0';
  if (out) *out = NULL;
  if (!name || !out || (!data && len > 0)) {
    if (err && errlen)
      snprintf(err, errlen, "setae_scene_load_mem: name, data and out must not be NULL");
    return SETAE_ERR_INVALID;
  }
  load_state st;
  begin(&st, name, err, errlen);
  st.mem = data;
  st.mem_len = len;
  parse(&st);
  read_scene(&st, out);
  return st.status;
}

int setae_material_load(const char *path, setae_material **out, char *err, size_t errlen) {
  return setae_material_load_for(path, NULL, out, err, errlen);
}

int setae_material_load_for(const char *path, const setae_scene *scene, setae_material **out,
                            char *err, size_t errlen) {
  if (err && errlen) err[0] = '\0';
  if (out) *out = NULL;
  if (!path || !out) {
    if (err && errlen) snprintf(err, errlen, "setae_material_load: path and out must not be NULL");
    return SETAE_ERR_INVALID;
  }
  load_state st;
  scene_values v;
  memset(&v, 0, sizeof v);
  sr_units u;
  if (parse_file(&st, path, err, errlen) == SETAE_OK && sr_read_units(&st, 0, &u) &&
      (v.units = u, sr_read_material(&st, &v))) {
    const char *T = NULL;
    double ct = u.named && setae_scene_units(scene, NULL, NULL, &T) ? u.time / sr_time_si(T) : 1;
    if (ct != 1) {
      for (size_t i = 0; i < v.taus.n; i++) v.taus.v[i] *= ct;
      v.tau *= ct;
    }
    int rc = v.prony ? setae_material_create_prony(v.g.n, v.g.v, v.taus.v, out)
                     : setae_material_create_standard_solid(v.rho, v.tau, out);
    sr_material_ok(&st, &v, rc);
  }
  finish(&st, &v);
  if (st.status != SETAE_OK) setae_material_free(out);
  return st.status;
}
