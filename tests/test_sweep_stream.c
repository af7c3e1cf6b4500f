/* test_sweep_stream.c: a sweep streams its rows in grid order to a scratch file as they finish
 * (memory holds only the rows that finished ahead of an earlier point), and a sweep that runs
 * out of memory mid-run (the ALLOC fault site, armed between two points) keeps a complete partial
 * map: the rows of the points finished, each byte for byte the row of an unfaulted sweep, in grid
 * order, and the line "# partial: K of N points finished (stopped: out of memory)". */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "scratch.h"
#include "setae/error.h"
#include "setae/io.h"
#include "setae/scene.h"
#include "setae/sweep.h"
#include "sweep/sweep_impl.h"
#include "util/fault.h"

enum { N = 12 };

static setae_sweep *make(const setae_scene *sc, unsigned threads) {
  setae_sweep *s = NULL;
  char err[512];
  CHECK(setae_sweep_create(sc, &s) == SETAE_OK);
  CHECK(setae_sweep_add_vary(s, "protocol.V=0.01:0.05:12", err, sizeof err) == SETAE_OK);
  CHECK(setae_sweep_prepare(s, 0, err, sizeof err) == SETAE_OK);
  setae_sweep_set_threads(s, threads);
  CHECK(setae_sweep_spool(s, at("map.csv"), err, sizeof err) == SETAE_OK);
  return s;
}

static int write_map(setae_sweep *s, const char *name) {
  char err[512];
  setae_output *o = NULL;
  int st = setae_output_begin(&o);
  if (!st) st = setae_output_add_sweep(o, at(name), s, err, sizeof err);
  if (!st) st = setae_output_commit(o, err, sizeof err);
  setae_output_abort(&o);
  return st;
}

/* the lines of a file (at most 64), each malloc'ed */
static size_t lines(const char *path, char *out[64]) {
  FILE *f = fopen(path, "r");
  size_t n = 0;
  char *b = NULL;
  size_t cap = 0;
  while (f && n < 64 && getline(&b, &cap, f) > 0) out[n++] = strdup(b);
  free(b);
  if (f) fclose(f);
  return n;
}

/* rows held in memory: those not spooled */
static size_t held(const setae_sweep *s) {
  size_t h = 0;
  for (size_t i = 0; i < s->npoints; i++) h += s->rows[i] != NULL;
  return h;
}

int main(int argc, char **argv) {
  if (argc < 2) return 1;
  snprintf(dir, sizeof dir, "/tmp/setae_sweep_stream_XXXXXX");
  if (!mkdtemp(dir)) return 1;
  char path[1024], err[512];
  snprintf(path, sizeof path, "%s/winkler_slp.ini", argv[1]);
  setae_scene *sc = NULL;
  CHECK(setae_scene_load(path, &sc, err, sizeof err) == SETAE_OK);

  /* the reference: every point, on 3 threads; after the run no row is held (all spooled), and the
   * scratch file has no name in the directory */
  setae_sweep *s = make(sc, 3);
  CHECK(setae_sweep_run(s, err, sizeof err) == SETAE_OK);
  CHECK(held(s) == 0);
  CHECK(entries() == 0);
  CHECK(setae_sweep_status(s, 3) == NULL && setae_sweep_point_done(s, 3));
  CHECK(write_map(s, "full.csv") == SETAE_OK);
  setae_sweep_free(&s);
  char *want[64], *got[64];
  size_t nwant = lines(at("full.csv"), want);
  CHECK(nwant == N + 1);

  /* the allocations of a point on this thread (threads 1: the points run here), its row's
   * store included */
  s = make(sc, 1);
  setae_fault_reset();
  CHECK(setae_sweep_run(s, err, sizeof err) == SETAE_OK);
  long per_point = setae_fault_count(SETAE_FAULT_ALLOC) / N;
  setae_sweep_free(&s);
  CHECK(per_point > 0);
  s = make(sc, 1);

  /* out of memory from the middle of the 6th point on: the 5 before it are the map */
  setae_fault_reset();
  setae_fault_arm(SETAE_FAULT_ALLOC, 5 * per_point + per_point / 2);
  int st = setae_sweep_run(s, err, sizeof err);
  setae_fault_reset();
  CHECK(st == SETAE_ERR_NOMEM);
  CHECK(strstr(err, "out of memory") != NULL);
  size_t k = setae_sweep_ndone(s);
  if (k != 5) fprintf(stderr, "k = %zu, per point %ld: %s\n", k, per_point, err);
  CHECK(k == 5);
  CHECK(write_map(s, "partial.csv") == SETAE_OK);
  setae_sweep_free(&s);
  size_t ngot = lines(at("partial.csv"), got);
  CHECK(ngot == k + 2);
  for (size_t j = 0; j < ngot && j < nwant && j <= k; j++)
    CHECK(!strcmp(got[j], want[j])); /* the header and each finished row, byte for byte */
  char last[128];
  snprintf(last, sizeof last, "# partial: %zu of %d points finished (stopped: out of memory)\n",
           k, N);
  CHECK(ngot == k + 2 && !strcmp(got[ngot - 1], last));

  for (size_t j = 0; j < nwant; j++) free(want[j]);
  for (size_t j = 0; j < ngot; j++) free(got[j]);
  unlink(at("full.csv"));
  unlink(at("partial.csv"));
  (void)put, (void)holds;
  rmdir(dir);
  setae_scene_free(&sc);
  CHECK_DONE();
}
