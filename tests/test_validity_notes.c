/* test_validity_notes.c: the homogenized model's validity notes (issue 21, "Results that tell the
 * truth"): a scene that breaks one of the model's own conditions (contact radius >> spacing, paper
 * Section 6; slender pillars, Section 3 eq. 11; R >> the cell size sqrt(A_e/pi), Section 6) gets
 * a "warning" key in the text summary and in the JSON, with the number that breaks it (computed
 * here from the geometry: a_m = sqrt(2 R delta00) for the non-adhesive displacement step); a scene
 * that satisfies them gets none. The run itself succeeds. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "io/scene_load.h"
#include "setae/error.h"
#include "setae/io.h"
#include "setae/scene.h"
#include "setae/solver.h"

typedef struct {
  char warning[2048];
  int nwarn;
} capture;

static void c_number(void *ctx, const char *key, double v) { (void)ctx, (void)key, (void)v; }
static void c_integer(void *ctx, const char *key, long v) { (void)ctx, (void)key, (void)v; }
static void c_text(void *ctx, const char *key, const char *v) {
  capture *c = ctx;
  if (strcmp(key, "warning")) return;
  c->nwarn++;
  snprintf(c->warning, sizeof c->warning, "%s", v);
}

/* the step of models/fibrillar_step.ini with b, l, spacing and R as given */
static void run(const char *b, const char *l, const char *spacing, const char *R, capture *c,
                char **json) {
  char text[1500];
  snprintf(text, sizeof text,
           "[material]\nmodel = standard-solid\nrho = 0.25\ntau = 2\n"
           "[foundation]\ntype = fibrillar\nE_inf = 1.0\nnu = 0.5\nb = %s\nl = %s\nspacing = %s\n"
           "lattice = square\n[punch]\nshape = sphere\nR = %s\n"
           "[protocol]\ntype = step-hold-retract\ndelta_max = 0.02\nt_hold = 20\nV = 0.002\n"
           "[adhesion]\nlaw = none\n[output]\nn = 11\n",
           b, l, spacing, R);
  setae_scene *sc = NULL;
  setae_solver *sv = NULL;
  char err[400];
  memset(c, 0, sizeof *c);
  *json = NULL;
  int st = setae_scene_load_mem("v.ini", text, strlen(text), &sc, err, sizeof err);
  if (st) printf("load: %s\n", err);
  CHECK(st == SETAE_OK);
  st = st ? st : setae_solver_create(sc, &sv);
  st = st ? st : setae_solver_run(sv);
  CHECK(st == SETAE_OK); /* it still runs */
  if (!st) {
    setae_summary_visitor v = {c_number, c_integer, c_text, c};
    setae_summary_visit(sc, sv, &v);
    CHECK(setae_summary_json(sc, sv, json) == SETAE_OK);
  }
  setae_solver_free(&sv);
  setae_scene_free(&sc);
}

/* the clause "NAME = X < T" with X the number printed as %.3g */
static int has_clause(const char *w, const char *name, double x, double thr) {
  char want[128];
  snprintf(want, sizeof want, "%s = %.3g < %g", name, x, thr);
  return strstr(w, want) != NULL;
}

int main(void) {
  capture c;
  char *json = NULL;
  /* models/fibrillar_step.ini: a_m/spacing = sqrt(0.2)/0.02 = 22, l/b = 4, R/cell = 443 */
  run("0.005", "0.02", "0.02", "5", &c, &json);
  CHECK(c.nwarn == 0);
  CHECK(json && !strstr(json, "\"warning\""));
  free(json);
  /* spacing 0.1: a_m/spacing = sqrt(2 5 0.02)/0.1 = 4.47 */
  run("0.005", "0.02", "0.1", "5", &c, &json);
  printf("spacing 0.1: %s\n", c.warning);
  CHECK(c.nwarn == 1 && has_clause(c.warning, "a_m/spacing", sqrt(2 * 5 * 0.02) / 0.1, 10));
  CHECK(!strstr(c.warning, "l/b") && !strstr(c.warning, "R/sqrt"));
  CHECK(json && strstr(json, "\"warning\":\"a_m/spacing = 4.47 < 10"));
  free(json);
  /* b = 0.008: l/b = 2.5 */
  run("0.008", "0.02", "0.02", "5", &c, &json);
  printf("b 0.008: %s\n", c.warning);
  CHECK(c.nwarn == 1 && has_clause(c.warning, "l/b", 0.02 / 0.008, 4));
  CHECK(!strstr(c.warning, "a_m/spacing") && !strstr(c.warning, "R/sqrt"));
  CHECK(json && strstr(json, "\"warning\":\"l/b = 2.5 < 4"));
  free(json);
  /* R = 0.1: R/sqrt(A_e/pi) = 0.1/sqrt(4e-4/pi) = 8.86, and a_m/spacing = sqrt(0.004)/0.02 = 3.16 */
  run("0.005", "0.02", "0.02", "0.1", &c, &json);
  printf("R 0.1: %s\n", c.warning);
  CHECK(c.nwarn == 1);
  CHECK(has_clause(c.warning, "a_m/spacing", sqrt(2 * 0.1 * 0.02) / 0.02, 10));
  CHECK(has_clause(c.warning, "R/sqrt(A_e/pi)", 0.1 / sqrt(4e-4 / 3.14159265358979323846), 10));
  CHECK(!strstr(c.warning, "l/b"));
  CHECK(json && strstr(json, "R/sqrt(A_e/pi) = 8.86 < 10"));
  free(json);
  CHECK_DONE();
}
