/* test_roundtrip_csv.c (issue 21, "outputs that read back in"): the force-curve reader of
 * `setae fit` (setae_fit_curve_read) takes `setae run`'s own CSV: columns chosen by name (t,
 * delta, Q, sigma; others such as a, phase, n_attached ignored), headers with units (t[s],
 * "Q [N]"), exact duplicate rows dropped, a jump (equal t, different Q) kept as two points. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "setae/error.h"
#include "setae/fit.h"
#include "setae/io.h"

static char path[128];

static int read_text(const char *text, setae_curve *c, char *err, size_t errlen) {
  FILE *f = fopen(path, "w");
  if (!f) return -1;
  fputs(text, f);
  fclose(f);
  err[0] = 0;
  return setae_fit_curve_read(path, c, err, errlen);
}

/* the homogenized run's header and rows, as `setae run` writes them */
static void run_csv_should_read(void) {
  char err[400];
  setae_curve c;
  int st = read_text("t,delta,a,Q,phase\n"
                     "0,0.1,1,0.0157,loading\n"
                     "0.5,0.1,1,0.0150,hold\n"
                     "1,0.08,1,-0.002,pinned\n"
                     "2,0.05,0.5,-0.001,receding\n"
                     "3,0.02,0,0,detached\n",
                     &c, err, sizeof err);
  if (st) fprintf(stderr, "run csv: %s\n", err);
  CHECK(st == SETAE_OK);
  CHECK(c.axis == SETAE_CURVE_T && c.n == 5 && !c.sigma);
  if (st == SETAE_OK && c.n == 5)
    CHECK(c.x[1] == 0.5 && c.Q[1] == 0.0150 && c.x[3] == 2 && c.Q[3] == -0.001 && c.Q[4] == 0);
  setae_curve_free(&c);
}

/* units in the header, as under a scene's [units]: t[s], delta[mm], Q[N]; blanks before '[' */
static void units_in_header_should_read(void) {
  char err[400];
  setae_curve c;
  int st = read_text("t[s],delta[mm],a[mm],Q[N],phase\n0,0.1,1,2,loading\n1,0.1,1,3,hold\n", &c,
                     err, sizeof err);
  if (st) fprintf(stderr, "units: %s\n", err);
  CHECK(st == SETAE_OK && c.n == 2 && c.axis == SETAE_CURVE_T);
  if (st == SETAE_OK && c.n == 2) CHECK(c.x[1] == 1 && c.Q[1] == 3);
  setae_curve_free(&c);
  st = read_text("t [s] , Q [N]\n0,1\n2,5\n", &c, err, sizeof err);
  if (st) fprintf(stderr, "units with blanks: %s\n", err);
  CHECK(st == SETAE_OK && c.n == 2);
  setae_curve_free(&c);
  /* a Q(delta) curve with a unit */
  st = read_text("delta[mm],Q[N],sigma[N]\n0.1,1,0.1\n0.05,0.5,0.1\n", &c, err, sizeof err);
  CHECK(st == SETAE_OK && c.axis == SETAE_CURVE_DELTA && c.n == 2 && c.sigma);
  setae_curve_free(&c);
  /* a bracket that does not close is refused, naming its column */
  st = read_text("t[s,Q\n0,1\n", &c, err, sizeof err);
  CHECK(st == SETAE_ERR_PARSE && strstr(err, ":1:") && strstr(err, "column 1"));
  if (!strstr(err, "column 1")) fprintf(stderr, "bad unit: %s\n", err);
}

/* the discrete engine's header: t,delta,a,Q,n_attached, a jump at an avalanche */
static void jump_should_stay_a_jump(void) {
  char err[400];
  setae_curve c;
  int st = read_text("t,delta,a,Q,n_attached\n"
                     "0,1,17,19.3,69\n"
                     "27.02,-0.70,17,-22.45,69\n"
                     "27.02,-0.70,16,-19.67,61\n"
                     "28,-0.8,16,-20.9,61\n",
                     &c, err, sizeof err);
  if (st) fprintf(stderr, "jump: %s\n", err);
  CHECK(st == SETAE_OK && c.n == 4);
  if (st == SETAE_OK && c.n == 4)
    CHECK(c.x[1] == 27.02 && c.x[2] == 27.02 && c.Q[1] == -22.45 && c.Q[2] == -19.67);
  setae_curve_free(&c);
}

/* an exact duplicate (an event row at a grid time) is one point; a time going back is refused */
static void duplicates_should_be_dropped(void) {
  char err[400];
  setae_curve c;
  int st = read_text("t,Q\n0,1\n1,2\n1,2\n2,3\n2,3\n2,3\n", &c, err, sizeof err);
  if (st) fprintf(stderr, "dup: %s\n", err);
  CHECK(st == SETAE_OK && c.n == 3);
  if (st == SETAE_OK && c.n == 3) CHECK(c.x[2] == 2 && c.Q[2] == 3);
  setae_curve_free(&c);
  st = read_text("t,Q\n0,1\n2,2\n1,3\n", &c, err, sizeof err);
  CHECK(st == SETAE_ERR_PARSE && strstr(err, ":4:") && strstr(err, "column t"));
  /* duplicates on a Q(delta) curve are dropped too; a hold (same delta, other Q) still refused */
  st = read_text("delta,Q\n0.1,1\n0.1,1\n0.05,0.5\n", &c, err, sizeof err);
  CHECK(st == SETAE_OK && c.n == 2);
  setae_curve_free(&c);
  st = read_text("delta,Q\n0.1,1\n0.1,2\n", &c, err, sizeof err);
  CHECK(st == SETAE_ERR_PARSE && strstr(err, ":3:") && strstr(err, "column delta"));
}

/* columns in any order, extra ones ignored by name (their text is never parsed) */
static void reordered_columns_should_read(void) {
  char err[400];
  setae_curve c;
  int st = read_text("phase,Q,note,t\nloading,1,x y,0\nhold,2,,0.5\ndetached,0,-,1\n", &c, err,
                     sizeof err);
  if (st) fprintf(stderr, "reordered: %s\n", err);
  CHECK(st == SETAE_OK && c.n == 3 && c.axis == SETAE_CURVE_T);
  if (st == SETAE_OK && c.n == 3) CHECK(c.x[1] == 0.5 && c.Q[1] == 2 && c.Q[2] == 0);
  setae_curve_free(&c);
  /* sigma anywhere */
  st = read_text("sigma,t,Q\n0.5,0,1\n0.25,1,2\n", &c, err, sizeof err);
  CHECK(st == SETAE_OK && c.n == 2 && c.sigma);
  if (st == SETAE_OK && c.sigma) CHECK(c.sigma[1] == 0.25 && c.x[1] == 1 && c.Q[1] == 2);
  setae_curve_free(&c);
  /* delta of an ignored column may be nan (force control after detachment) */
  st = read_text("t,delta,a,Q,phase\n0,0.1,1,1,loading\n1,nan,0,0,detached\n", &c, err, sizeof err);
  CHECK(st == SETAE_OK && c.n == 2);
  setae_curve_free(&c);
  /* refusals: no Q, two t, a short row, a bad number in a used column */
  const char *bad[] = {"t,a\n0,1\n", "t,Q,t\n0,1,2\n", "t,Q,phase\n0,1\n", "a,t,Q\n1,0,x\n"};
  const char *want[] = {":1: expected the header", ":1: column 3", ":2: expected 3",
                        ":2: column Q"};
  for (int i = 0; i < 4; i++) {
    st = read_text(bad[i], &c, err, sizeof err);
    if (st != SETAE_ERR_PARSE || !strstr(err, want[i])) fprintf(stderr, "bad %d: %s\n", i, err);
    CHECK(st == SETAE_ERR_PARSE && strstr(err, want[i]) && !strchr(err, '\n'));
    CHECK(c.n == 0 && c.x == NULL);
  }
}

int main(void) {
  snprintf(path, sizeof path, "test_roundtrip_csv_%ld.csv", (long)getpid());
  run_csv_should_read();
  units_in_header_should_read();
  jump_should_stay_a_jump();
  duplicates_should_be_dropped();
  reordered_columns_should_read();
  remove(path);
  CHECK_DONE();
}
