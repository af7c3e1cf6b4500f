/* map_csv.c: the sweep's map file, one CSV row per finished point in grid order (setae/sweep.h). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "setae/error.h"
#include "sweep/sweep_impl.h"

/* Writes one CSV field, quoted (RFC 4180) where it must be. */
static void put_field(FILE *f, const char *t) {
  size_t n = strlen(t);
  int q = n && (t[0] == ' ' || t[0] == '\t' || t[n - 1] == ' ' || t[n - 1] == '\t');
  for (const char *p = t; *p && !q; p++)
    q = *p == ',' || *p == '"' || *p == '\r' || *p == '\n';
  if (!q) {
    fputs(t, f);
    return;
  }
  fputc('"', f);
  for (const char *p = t; *p; p++) {
    if (*p == '"') fputc('"', f);
    fputc(*p, f);
  }
  fputc('"', f);
}

/* The columns: the ordered union of the schemas' key sequences, each schema taken in the order
 * of its first row in grid order. cols[] points into the schemas; map[k][j] is the column of the
 * j-th key of schema k. */
typedef struct {
  const char **cols;
  size_t ncols;
  size_t **map;
  size_t nmap;
} columns;

static void columns_free(columns *c) {
  free(c->cols);
  if (c->map)
    for (size_t k = 0; k < c->nmap; k++)
      free(c->map[k]);
  free(c->map);
}

static size_t col_find(const columns *c, const char *key) {
  for (size_t j = 0; j < c->ncols; j++)
    if (!strcmp(c->cols[j], key)) return j;
  return SIZE_MAX;
}

static int merge_schema(columns *c, const sweep_schema *sc) {
  size_t pos = SIZE_MAX; /* the column of the last key placed; SIZE_MAX: before the first */
  const char *k = sc->keys;
  for (size_t j = 0; j < sc->nkeys; j++, k += strlen(k) + 1) {
    size_t at = col_find(c, k);
    if (at != SIZE_MAX) {
      pos = at;
      continue;
    }
    size_t ins = pos == SIZE_MAX ? 0 : pos + 1;
    memmove(c->cols + ins + 1, c->cols + ins, (c->ncols - ins) * sizeof *c->cols);
    c->cols[ins] = k;
    c->ncols++;
    pos = ins;
  }
  return SETAE_OK;
}

static int build_columns(const setae_sweep *s, columns *c) {
  size_t total = 0;
  for (size_t k = 0; k < s->nschemas; k++)
    total += s->schemas[k].nkeys;
  c->cols = malloc((total ? total : 1) * sizeof *c->cols);
  c->map = calloc(s->nschemas ? s->nschemas : 1, sizeof *c->map);
  c->ncols = 0;
  c->nmap = s->nschemas;
  if (!c->cols || !c->map) return SETAE_ERR_NOMEM;
  /* schemas in the order of their first row in grid order (each knows its first point) */
  size_t *order = malloc((s->nschemas ? s->nschemas : 1) * sizeof *order);
  if (!order) return SETAE_ERR_NOMEM;
  for (size_t k = 0; k < s->nschemas; k++) {
    size_t j = k;
    for (; j > 0 && s->schemas[order[j - 1]].first > s->schemas[k].first; j--)
      order[j] = order[j - 1];
    order[j] = k;
  }
  for (size_t k = 0; k < s->nschemas; k++)
    merge_schema(c, &s->schemas[order[k]]);
  free(order);
  for (size_t k = 0; k < s->nschemas; k++) {
    const sweep_schema *sc = &s->schemas[k];
    c->map[k] = malloc((sc->nkeys ? sc->nkeys : 1) * sizeof **c->map);
    if (!c->map[k]) return SETAE_ERR_NOMEM;
    const char *key = sc->keys;
    for (size_t j = 0; j < sc->nkeys; j++, key += strlen(key) + 1)
      c->map[k][j] = col_find(c, key);
  }
  return SETAE_OK;
}

typedef struct {
  FILE *f;
  const columns *c;
  const char **cell;
} map_rows;

/* One row of the map (a setae_sweep_foreach callback). */
static int put_row(void *ctx, const setae_sweep *s, size_t i) {
  const map_rows *m = ctx;
  FILE *f = m->f;
  const columns *c = m->c;
  const char **cell = m->cell;
  const sweep_row *r = s->rows[i];
  double x[SETAE_SWEEP_KEYS_MAX];
  setae_sweep_point(s, i, x);
  for (size_t k = 0; k < s->nkeys; k++) {
    char b[40];
    setae_sweep_format_number(b, sizeof b, x[k]);
    fputs(b, f);
    fputc(',', f);
  }
  put_field(f, r->status);
  fputc(',', f);
  put_field(f, r->message);
  for (size_t j = 0; j < c->ncols; j++)
    cell[j] = NULL;
  if (r->schema != SIZE_MAX) {
    const char *v = r->values;
    for (size_t j = 0; j < r->nvalues; j++, v += strlen(v) + 1)
      cell[c->map[r->schema][j]] = v;
  }
  for (size_t j = 0; j < c->ncols; j++) {
    fputc(',', f);
    if (cell[j]) put_field(f, cell[j]);
  }
  fputc('\n', f);
  return 0;
}

static int write_map(FILE *f, const void *ctx, char *err, size_t errlen) {
  const setae_sweep *s = ctx;
  columns c = {NULL, 0, NULL, 0};
  const char **cell = NULL;
  int st = build_columns(s, &c);
  if (!st) {
    cell = malloc((c.ncols ? c.ncols : 1) * sizeof *cell);
    if (!cell) st = SETAE_ERR_NOMEM;
  }
  if (st) {
    columns_free(&c);
    if (err && errlen) snprintf(err, errlen, "out of memory");
    return st;
  }
  for (size_t k = 0; k < s->nkeys; k++) {
    put_field(f, s->keys[k]);
    fputc(',', f);
  }
  fputs("status,message", f);
  for (size_t j = 0; j < c.ncols; j++) {
    fputc(',', f);
    put_field(f, c.cols[j]);
  }
  fputc('\n', f);
  map_rows mr = {f, &c, cell};
  if (setae_sweep_foreach((setae_sweep *)s, put_row, &mr) != SETAE_OK) {
    free(cell);
    columns_free(&c);
    if (err && errlen) snprintf(err, errlen, "cannot read the rows back from their scratch file");
    return SETAE_ERR_IO;
  }
  if (s->ndone < s->npoints)
    fprintf(f, "# partial: %zu of %zu points finished (stopped%s)\n", s->ndone, s->npoints,
            s->out_of_memory ? ": out of memory" : "");
  free(cell);
  columns_free(&c);
  return SETAE_OK;
}

int setae_output_add_sweep(setae_output *o, const char *path, const setae_sweep *s, char *err,
                           size_t errlen) {
  if (!o || !path || !s || !s->prepared) {
    if (err && errlen) snprintf(err, errlen, "no sweep to write");
    return SETAE_ERR_INVALID;
  }
  return setae_output_add(o, path, write_map, s, err, errlen);
}
