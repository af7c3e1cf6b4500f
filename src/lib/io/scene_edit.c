/* scene_edit.c: a scene file with some parameters replaced (the fitted scene of 'setae fit'),
 * checked by reading it back (setae/io.h, setae_scene_edit). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/scene_load.h"
#include "setae/error.h"
#include "setae/protocol.h"
#include "setae/fit.h"
#include "setae/io.h"
#include "setae/material.h"
#include "setae/scene.h"
#include "util/fault.h"
#include "util/lines.h"

#define EDIT_MAX_KEYS 16
#define EDIT_LINE_MAX 4096 /* a longer line is refused here; the loader refuses one over 199 */

/* A growing text buffer; ok = 0 once an allocation failed. */
typedef struct {
  char *s;
  size_t len, cap;
  int ok;
} sbuf;

static void put(sbuf *b, const char *text, size_t n) {
  if (!b->ok) return;
  if (b->len + n + 1 > b->cap) {
    size_t nc = b->cap ? 2 * b->cap : 4096;
    while (nc < b->len + n + 1) nc *= 2;
    char *ns = setae_realloc(b->s, nc);
    if (!ns) {
      b->ok = 0;
      return;
    }
    b->s = ns;
    b->cap = nc;
  }
  memcpy(b->s + b->len, text, n);
  b->len += n;
  b->s[b->len] = 0;
}
static void puts_(sbuf *b, const char *text) { put(b, text, strlen(text)); }

/* [name] of a section header line (blanks trimmed) into sec; 1 if the line is one */
static int section_of(const char *line, size_t n, char *sec, size_t seclen) {
  size_t i = 0;
  while (i < n && (line[i] == ' ' || line[i] == '\t')) i++;
  if (i == n || line[i] != '[') return 0;
  const char *e = memchr(line + i, ']', n - i);
  if (!e) return 0;
  const char *b = line + i + 1;
  while (b < e && (*b == ' ' || *b == '\t')) b++;
  while (e > b && (e[-1] == ' ' || e[-1] == '\t')) e--;
  if ((size_t)(e - b) >= seclen) return 0;
  memcpy(sec, b, (size_t)(e - b));
  sec[e - b] = 0;
  return 1;
}

/* the key of a "key = value" or "key: value" line into key; 1 if the line is one. As the
 * loader (inih) reads it: the key ends at the first '=' or ':'; an indented line is a key only
 * when no key is open in the section (key_open = 0), else it continues that key. */
static int key_of(const char *line, size_t n, int key_open, char *key, size_t keylen) {
  size_t i = 0;
  while (i < n && (line[i] == ' ' || line[i] == '\t')) i++;
  if (i == n || (i > 0 && key_open) || line[i] == '#' || line[i] == ';' || line[i] == '[')
    return 0;
  const char *b = line + i, *eq = b;
  while (eq < line + n && *eq != '=' && *eq != ':') eq++;
  if (eq == line + n) return 0;
  const char *e = eq;
  while (e > b && (e[-1] == ' ' || e[-1] == '\t')) e--;
  if ((size_t)(e - b) >= keylen || e == b) return 0;
  memcpy(key, b, (size_t)(e - b));
  key[e - b] = 0;
  return 1;
}

/* a blank line or a comment: it neither ends nor continues a key (inih) */
static int blank_or_comment(const char *line, size_t n) {
  size_t i = 0;
  while (i < n && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) i++;
  return i == n || line[i] == '#' || line[i] == ';';
}

/* an indented non-blank line: the continuation of the key before */
static int continuation(const char *line, size_t n) {
  if (n == 0 || (line[0] != ' ' && line[0] != '\t')) return 0;
  for (size_t i = 0; i < n; i++)
    if (line[i] != ' ' && line[i] != '\t' && line[i] != '\r') return line[i] != '#' && line[i] != ';';
  return 0;
}

typedef struct {
  char sec[32], key[32];
  double v;
  int done;
  int replace_only; /* issue 21: a companion edit that replaces a key present, never adds it */
} edit;

/* "key = %.17g" for the edits of section sec not yet written */
static void put_pending(sbuf *b, edit *ed, size_t ne, const char *sec) {
  char line[128];
  for (size_t i = 0; i < ne; i++)
    if (!ed[i].done && !ed[i].replace_only && !strcmp(ed[i].sec, sec)) {
      snprintf(line, sizeof line, "%s = %.17g\n", ed[i].key, ed[i].v);
      puts_(b, line);
      ed[i].done = 1;
    }
}

/* issue 21: the material of scene sc as [material] keys (model, then rho and tau, or g and tau
 * three to a line), each number %.17g so that it reads back exactly */
static void put_material(sbuf *b, const setae_scene *sc) {
  const setae_material *m = setae_scene_material(sc);
  size_t n = setae_material_nterms(m);
  const double *g = setae_material_g(m), *tau = setae_material_tau(m);
  char line[96];
  if (n == 1) {
    snprintf(line, sizeof line, "model = standard-solid\nrho = %.17g\n", setae_material_rho(m));
    puts_(b, line);
    snprintf(line, sizeof line, "tau = %.17g\n", tau[0]);
    puts_(b, line);
    return;
  }
  puts_(b, "model = prony\n");
  for (int pass = 0; pass < 2; pass++) {
    const double *x = pass ? tau : g;
    puts_(b, pass ? "tau =" : "g =");
    for (size_t i = 0; i < n; i++) {
      snprintf(line, sizeof line, "%s %.17g%s", i % 3 == 0 && i ? "\n   " : "", x[i],
               i + 1 < n ? "," : "\n");
      puts_(b, line);
    }
  }
}

/* issue 22: the numbers of scene sc's cyclic protocol as [protocol] keys, each %.17g: with
 * delta_min as frequency and shares (the phases' lengths need not follow one speed), to full
 * detachment as V, t_hold, t_rest, under force control with t_approach too */
static int cyclic_key(const char *key) {
  static const char *const keys[] = {"cycles", "delta_max", "Q_max", "delta_min", "V", "t_hold",
                                     "t_rest", "t_approach", "frequency", "shares"};
  for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++)
    if (!strcmp(key, keys[i])) return 1;
  return 0;
}

static void put_cyclic(sbuf *b, const setae_scene *sc) {
  double c = 0, vmax = 0, dmin = 0, th = 0, tr = 0, V = 0, f = 0, ta = 0;
  int force = setae_scene_get_param(sc, "protocol.Q_max", &vmax, NULL, 0) == SETAE_OK;
  if (!force) setae_scene_get_param(sc, "protocol.delta_max", &vmax, NULL, 0);
  setae_scene_get_param(sc, "protocol.cycles", &c, NULL, 0);
  setae_scene_get_param(sc, "protocol.t_hold", &th, NULL, 0);
  setae_scene_get_param(sc, "protocol.t_rest", &tr, NULL, 0);
  char line[200];
  snprintf(line, sizeof line, "cycles = %.17g\n%s = %.17g\n", c, force ? "Q_max" : "delta_max",
           vmax);
  puts_(b, line);
  if (setae_scene_get_param(sc, "protocol.delta_min", &dmin, NULL, 0) == SETAE_OK &&
      setae_scene_get_param(sc, "protocol.frequency", &f, NULL, 0) == SETAE_OK) {
    const setae_protocol *p = setae_scene_protocol(sc);
    const double *t = setae_protocol_knot_times(p);
    double T = t[4]; /* one cycle: approach, hold, retraction, rest */
    snprintf(line, sizeof line, "delta_min = %.17g\nfrequency = %.17g\n", dmin, 1 / T);
    puts_(b, line);
    snprintf(line, sizeof line, "shares = %.17g, %.17g, %.17g, %.17g\n", t[1] / T,
             (t[2] - t[1]) / T, (t[3] - t[2]) / T, (t[4] - t[3]) / T);
    puts_(b, line);
    return;
  }
  setae_scene_get_param(sc, "protocol.V", &V, NULL, 0);
  if (force) {
    setae_scene_get_param(sc, "protocol.t_approach", &ta, NULL, 0);
    snprintf(line, sizeof line, "t_approach = %.17g\n", ta);
    puts_(b, line);
  }
  snprintf(line, sizeof line, "V = %.17g\nt_hold = %.17g\nt_rest = %.17g\n", V, th, tr);
  puts_(b, line);
}

int setae_scene_edit_mem(const char *path, const char *data, size_t data_len,
                         const char *comment, size_t nkeys, const char *const keys[],
                         const double values[], char **text, size_t *len, char *err,
                         size_t errlen) {
  if (!err) errlen = 0;
  if (text) *text = NULL;
  if (len) *len = 0;
  if (!path || !text || !len || (nkeys && (!keys || !values)) || nkeys > EDIT_MAX_KEYS) {
    snprintf(err, errlen, "setae_scene_edit: invalid arguments");
    return SETAE_ERR_INVALID;
  }
  edit ed[EDIT_MAX_KEYS];
  for (size_t i = 0; i < nkeys; i++) {
    const char *dot = strchr(keys[i], '.');
    if (!dot || dot == keys[i] || (size_t)(dot - keys[i]) >= sizeof ed[i].sec ||
        strlen(dot + 1) >= sizeof ed[i].key || !dot[1] || !isfinite(values[i])) {
      snprintf(err, errlen, "setae_scene_edit: bad key '%.40s' or value", keys[i]);
      return SETAE_ERR_INVALID;
    }
    memcpy(ed[i].sec, keys[i], (size_t)(dot - keys[i]));
    ed[i].sec[dot - keys[i]] = 0;
    snprintf(ed[i].key, sizeof ed[i].key, "%s", dot + 1);
    ed[i].v = values[i];
    ed[i].done = 0;
    ed[i].replace_only = 0;
  }
  size_t ne = nkeys; /* the edits asked for, then their companions (issue 21) */
  /* p_c replaces Schapery's fracture form Gc, b, chi (eq. 63) */
  int pc_edit = 0;
  for (size_t i = 0; i < nkeys; i++)
    pc_edit |= !strcmp(ed[i].sec, "adhesion") && !strcmp(ed[i].key, "p_c");

  sbuf in = {NULL, 0, 0, 1}, out = {NULL, 0, 0, 1};
  if (!data && data_len) {
    snprintf(err, errlen, "setae_scene_edit: invalid arguments");
    return SETAE_ERR_INVALID;
  }
  /* every byte of the input through the loaders' byte-exact line reader (util/lines.h): a NUL
   * or control byte anywhere is refused with its line and column, so nothing after it can hide
   * from the editor's string functions (the input itself need not load: the edit may add a
   * missing key; the edited text is loaded below) */
  {
    setae_lines rd;
    char line[EDIT_LINE_MAX + 1], why[200];
    setae_lines_status ls;
    setae_lines_mem(&rd, data ? data : "", data ? data_len : 0);
    while ((ls = setae_lines_next(&rd, line, EDIT_LINE_MAX, NULL)) == SETAE_LINES_OK) {
    }
    if (ls != SETAE_LINES_END) {
      snprintf(err, errlen, "%s:%d: %s", path, rd.lineno,
               setae_lines_message(&rd, ls, line, EDIT_LINE_MAX, why, sizeof why));
      return SETAE_ERR_INVALID;
    }
  }
  put(&in, data ? data : "", data ? data_len : 0);
  if (!in.ok) {
    snprintf(err, errlen, "%s: out of memory", path);
    return SETAE_ERR_NOMEM;
  }
  /* issue 21: what the edits change beyond their own keys, from the scene as it loads now:
   * - foundation.b moves [adhesion] b too where it is given (the same pillar radius);
   * - foundation.E_inf or a material.* key on a scene whose material comes from a file
   *   ([material] file =): the edited value overrides the file's, so the material is written
   *   out in the scene (its spectrum in the scene's units, with material.* edits applied) and
   *   the file = line is kept as a comment; the foundation's E_inf is then written too. */
  setae_scene *sc_in = NULL; /* the input as it loads, with the edits that rewrite a section
                              * (material, a cyclic protocol) applied */
  int inline_material = 0;
  for (size_t i = 0; i < nkeys && !sc_in; i++)
    if (!strcmp(keys[i], "foundation.E_inf") || !strncmp(keys[i], "material.", 9) ||
        !strncmp(keys[i], "protocol.", 9))
      if (setae_scene_load_mem(path, in.s ? in.s : "", in.len, &sc_in, NULL, 0) != SETAE_OK)
        break;
  {
    int e_inf = 0, mat = 0, b_found = 0, b_adh = 0;
    for (size_t i = 0; i < nkeys; i++) {
      e_inf |= !strcmp(keys[i], "foundation.E_inf");
      mat |= !strcmp(ed[i].sec, "material");
      b_found |= !strcmp(keys[i], "foundation.b");
      b_adh |= !strcmp(keys[i], "adhesion.b");
    }
    if (b_found && !b_adh && !pc_edit && ne < EDIT_MAX_KEYS) { /* p_c: b is commented out */
      for (size_t i = 0; i < nkeys; i++)
        if (!strcmp(keys[i], "foundation.b")) {
          ed[ne] = ed[i];
          snprintf(ed[ne].sec, sizeof ed[ne].sec, "adhesion");
          ed[ne].replace_only = 1;
          ne++;
          break;
        }
    }
    if ((e_inf || mat) && sc_in) {
      /* does the text name a material file? */
      char sec0[64] = "", key0[64], name0[64];
      int open0 = 0;
      for (const char *q = in.s ? in.s : ""; *q;) {
        const char *e = strchr(q, '\n');
        size_t n = e ? (size_t)(e - q) : strlen(q);
        if (section_of(q, n, name0, sizeof name0)) {
          snprintf(sec0, sizeof sec0, "%s", name0);
          open0 = 0;
        } else if (!(open0 && continuation(q, n)) && key_of(q, n, open0, key0, sizeof key0)) {
          open0 = 1;
          if (!strcmp(sec0, "material") && !strcmp(key0, "file")) inline_material = 1;
        }
        q += n + (e ? 1 : 0);
      }
      double E = 0;
      if (inline_material) {
        for (size_t i = 0; i < nkeys && inline_material; i++)
          if (!strcmp(ed[i].sec, "material") &&
              setae_scene_set_param(sc_in, keys[i], values[i], NULL, 0) != SETAE_OK)
            inline_material = 0; /* the read-back below says why */
        for (size_t i = 0; i < nkeys; i++)
          if (!strcmp(ed[i].sec, "material")) ed[i].done = 1;
      }
      if (inline_material && !e_inf && ne < EDIT_MAX_KEYS &&
          setae_scene_get_param(sc_in, "foundation.E_inf", &E, NULL, 0) == SETAE_OK) {
        snprintf(ed[ne].sec, sizeof ed[ne].sec, "foundation");
        snprintf(ed[ne].key, sizeof ed[ne].key, "E_inf");
        ed[ne].v = E;
        ed[ne].done = 0;
        ed[ne].replace_only = 0;
        ne++;
      }
    }
  }
  /* issue 22: a protocol.* edit on a cyclic scene: the whole protocol written out from the
   * edited scene (a frequency edit changes every phase; a speed edit two of them) */
  int inline_protocol = 0;
  {
    int pr = 0;
    for (size_t i = 0; i < nkeys; i++) pr |= !strncmp(keys[i], "protocol.", 9);
    if (pr && sc_in && setae_protocol_is_cyclic(setae_scene_protocol(sc_in))) {
      inline_protocol = 1;
      for (size_t i = 0; i < nkeys && inline_protocol; i++)
        if (!strncmp(keys[i], "protocol.", 9) &&
            setae_scene_set_param(sc_in, keys[i], values[i], NULL, 0) != SETAE_OK)
          inline_protocol = 0; /* the read-back below says why */
      for (size_t i = 0; i < nkeys && i < EDIT_MAX_KEYS && inline_protocol; i++)
        if (!strncmp(keys[i], "protocol.", 9)) ed[i].done = 1;
    }
  }
  int ncomment = 0;
  if (comment) {
    /* each line of the comment as a '#' line */
    const char *c = comment;
    while (*c) {
      ncomment++;
      const char *e = strchr(c, '\n');
      size_t n = e ? (size_t)(e - c) : strlen(c);
      puts_(&out, "# ");
      put(&out, c, n);
      puts_(&out, "\n");
      c += n + (e ? 1 : 0);
    }
  }
  char sec[64] = "", key[64];
  int skipping = 0; /* dropping the continuation lines of a replaced key */
  int key_open = 0; /* a key line was seen in this section (indented lines continue it) */
  const char *p = in.s ? in.s : "";
  while (*p) {
    const char *e = strchr(p, '\n');
    size_t n = e ? (size_t)(e - p) : strlen(p);
    size_t nn = n + (e ? 1 : 0);
    char name[64];
    if (skipping && continuation(p, n)) {
      p += nn;
      continue;
    }
    if (!(skipping && blank_or_comment(p, n))) skipping = 0;
    if (key_open && continuation(p, n)) {
      put(&out, p, n); /* a continuation of a key kept */
      puts_(&out, "\n");
    } else if (section_of(p, n, name, sizeof name)) {
      key_open = 0;
      put_pending(&out, ed, ne, sec); /* keys the old section did not have */
      snprintf(sec, sizeof sec, "%s", name);
      put(&out, p, n);
      puts_(&out, "\n");
      if (inline_material && !strcmp(sec, "material")) {
        puts_(&out, "# the material of the file below, written out with the edited values "
                    "(they override the file's)\n");
        put_material(&out, sc_in);
      }
      if (inline_protocol && !strcmp(sec, "protocol")) {
        puts_(&out, "# the cycle with the edited values (the keys it had are kept below as "
                    "comments)\n");
        put_cyclic(&out, sc_in);
      }
    } else if (inline_protocol && !strcmp(sec, "protocol") &&
               key_of(p, n, key_open, key, sizeof key) && cyclic_key(key)) {
      key_open = 1;
      puts_(&out, "# ");
      put(&out, p, n);
      puts_(&out, "\n");
      skipping = 1;
    } else if (inline_material && !strcmp(sec, "material") &&
               key_of(p, n, key_open, key, sizeof key)) {
      key_open = 1;
      puts_(&out, "# ");
      put(&out, p, n);
      puts_(&out, "\n");
      skipping = 1;
    } else if (key_of(p, n, key_open, key, sizeof key)) {
      key_open = 1;
      int hit = 0;
      char line[160];
      for (size_t i = 0; i < ne && !hit; i++)
        if (!strcmp(ed[i].sec, sec) && !strcmp(ed[i].key, key)) {
          snprintf(line, sizeof line, "%s = %.17g\n", key, ed[i].v);
          puts_(&out, line);
          ed[i].done = 1;
          hit = 1;
        }
      if (!hit && pc_edit && !strcmp(sec, "adhesion") &&
          (!strcmp(key, "Gc") || !strcmp(key, "b") || !strcmp(key, "chi"))) {
        puts_(&out, "# replaced by the fitted p_c: ");
        hit = 1;
        put(&out, p, n);
        puts_(&out, "\n");
      } else if (!hit) {
        put(&out, p, n);
        puts_(&out, "\n");
      } else {
        skipping = 1;
      }
    } else {
      put(&out, p, n);
      puts_(&out, "\n");
    }
    p += nn;
  }
  put_pending(&out, ed, ne, sec);
  for (size_t i = 0; i < ne; i++) /* a section the file does not have */
    if (!ed[i].done && !ed[i].replace_only) {
      puts_(&out, "\n[");
      puts_(&out, ed[i].sec);
      puts_(&out, "]\n");
      put_pending(&out, ed, ne, ed[i].sec);
    }
  setae_scene_free(&sc_in);
  if (!out.ok) {
    free(in.s);
    free(out.s);
    snprintf(err, errlen, "%s: out of memory", path);
    return SETAE_ERR_NOMEM;
  }
  /* read back: the file must load, and give every value exactly */
  setae_scene *sc = NULL;
  char lerr[400];
  int st = setae_scene_load_mem(path, out.s ? out.s : "", out.len, &sc, lerr, sizeof lerr);
  if (st != SETAE_OK) {
    /* the input's own error, with its own line numbers, if it has one */
    setae_scene *sc0 = NULL;
    char err0[400];
    int st0 = setae_scene_load_mem(path, in.s ? in.s : "", in.len,
                                   &sc0, err0, sizeof err0);
    setae_scene_free(&sc0);
    if (st0 != SETAE_OK)
      snprintf(err, errlen, "%s", err0);
    else
      snprintf(err, errlen, "the edited scene does not load (line numbers of the edited text, "
                            "after %d comment lines): %s", ncomment, lerr);
  } else {
    for (size_t i = 0; i < nkeys && st == SETAE_OK; i++) {
      double v;
      st = setae_scene_get_param(sc, keys[i], &v, lerr, sizeof lerr);
      if (st != SETAE_OK)
        snprintf(err, errlen, "the edited scene: %s", lerr);
      else if (!(fabs(v - values[i]) <= 1e-14 * fabs(values[i]))) { /* rho: via g, to an ulp */
      snprintf(err, errlen, "the edited scene gives %s = %.17g, not %.17g", keys[i], v,
                 values[i]);
        st = SETAE_ERR_INVALID;
      }
    }
  }
  setae_scene_free(&sc);
  free(in.s);
  if (st != SETAE_OK) {
    free(out.s);
    return st;
  }
  *text = out.s;
  *len = out.len;
  return SETAE_OK;
}

int setae_scene_edit(const char *path, const char *comment, size_t nkeys,
                     const char *const keys[], const double values[], char **text, size_t *len,
                     char *err, size_t errlen) {
  if (!err) errlen = 0;
  if (text) *text = NULL;
  if (len) *len = 0;
  if (!path) {
    snprintf(err, errlen, "setae_scene_edit: invalid arguments");
    return SETAE_ERR_INVALID;
  }
  FILE *f = fopen(path, "rb");
  if (!f) {
    snprintf(err, errlen, "%s: cannot open for reading", path);
    return SETAE_ERR_IO;
  }
  sbuf in = {NULL, 0, 0, 1};
  char chunk[4096];
  size_t got;
  while ((got = fread(chunk, 1, sizeof chunk, f)) > 0) put(&in, chunk, got);
  int rd_err = ferror(f);
  fclose(f);
  if (rd_err || !in.ok) {
    free(in.s);
    snprintf(err, errlen, "%s: %s", path, rd_err ? "read error" : "out of memory");
    return rd_err ? SETAE_ERR_IO : SETAE_ERR_NOMEM;
  }
  int st = setae_scene_edit_mem(path, in.s, in.len, comment, nkeys, keys, values, text, len, err,
                                errlen);
  free(in.s);
  return st;
}
