/* test_output_full.c: a full disk is reported as such (ENOSPC, "No space left on device"), with
 * the file named, whether the writer meets it in the middle (a stdio buffer flushed by fprintf) or
 * at the end (the last fflush); nothing is left behind. The full disk is /dev/full behind the
 * target's temporary file (the test hook setae_output_fail_space). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "setae/error.h"
#include "setae/io.h"
#include "io/output_hooks.h"

#include "scratch.h"

static int write_text(FILE *f, const void *ctx, char *err, size_t errlen) {
  (void)err, (void)errlen;
  return fputs(ctx, f) == EOF ? SETAE_ERR_IO : SETAE_OK;
}

/* a writer that ignores its stream errors (as the sweep's map writer does) and then does
 * something that sets errno to an unrelated value */
static int write_careless(FILE *f, const void *ctx, char *err, size_t errlen) {
  (void)ctx, (void)err, (void)errlen;
  for (int k = 0; k < 5000; k++) fprintf(f, "%d,%d\n", k, k * k);
  (void)strtod("1e999", NULL); /* ERANGE */
  return SETAE_OK;
}

/* the target k of a two-file transaction on a full disk: the message names it and says ENOSPC */
static void full(int which, int big) {
  enum { N = 20000 };
  static setae_row rows[N];
  for (size_t k = 0; k < N; k++) rows[k] = (setae_row){(double)k, 0.1, 1, 2, SETAE_PHASE_LOADING, 0};
  char err[512] = "";
  setae_output *o = NULL;
  CHECK(setae_output_begin(&o) == SETAE_OK);
  setae_output_fail_space(o, (size_t)which);
  int st = setae_output_add(o, at("first.csv"), write_text, "t\n1\n", err, sizeof err);
  if (!st && which == 1) {
    st = big == 2 ? setae_output_add(o, at("second.csv"), write_careless, NULL, err, sizeof err)
         : big    ? setae_output_add_rows(o, at("second.csv"), N, rows, err, sizeof err)
                  : setae_output_add_rows(o, at("second.csv"), 2, rows, err, sizeof err);
  }
  if (!st) st = setae_output_commit(o, err, sizeof err);
  setae_output_abort(&o);
  CHECK(st == SETAE_ERR_IO);
  const char *name = which == 0 ? "first.csv" : "second.csv";
  if (!strstr(err, name) || !strstr(err, "No space left on device"))
    fprintf(stderr, "target %d (big %d): '%s'\n", which, big, err);
  CHECK(strstr(err, name) != NULL);
  CHECK(strstr(err, "No space left on device") != NULL);
  CHECK(entries() == 0); /* no output, no temporary file */
}

int main(void) {
  snprintf(dir, sizeof dir, "/tmp/setae_output_full_XXXXXX");
  if (!mkdtemp(dir)) return 1;
  full(0, 0); /* the last fflush fails */
  full(1, 0);
  full(1, 1); /* fprintf fails in the middle: the writer stops at once */
  full(1, 2); /* the writer goes on after the error, and errno is overwritten */
  (void)put, (void)holds;
  rmdir(dir);
  CHECK_DONE();
}
