/* test_onepass_direct.c: the closed-form Schapery unloading solved point by point (no IDA,
 * setae_solver_set_direct_unloading, the default) against IDA on the same closed-form DAE at
 * rtol 1e-11 (direct unloading off): the event values to 1e-8 and the rows at explicit output
 * times to 1e-8 of their scales, with the direct run at rtol 1e-6 (its events do not depend on
 * rtol); a 10-term Prony material as well. One handle reused over scenes (setae_solver_set_scene)
 * gives the summaries of fresh handles bitwise. A scene the direct unloading cannot follow
 * (p_c = 1e20: incubation that never ends) falls back to IDA, whose failure is reported. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "homogenized/schapery_cf.h"
#include "setae/error.h"
#include "setae/io.h"
#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/scene.h"
#include "setae/solver.h"
#include "testkit.h"

static setae_scene *load(const char *dir, const char *file, const char *mat) {
  char path[1024], err[512];
  snprintf(path, sizeof path, "%s/%s", dir, file);
  setae_scene *sc = NULL;
  if (setae_scene_load(path, &sc, err, sizeof err)) {
    fprintf(stderr, "%s\n", err);
    return NULL;
  }
  if (mat) {
    setae_material *m = NULL;
    snprintf(path, sizeof path, "%s/materials/%s", dir, mat);
    if (setae_material_load(path, &m, err, sizeof err) || setae_scene_set_material(sc, m)) {
      fprintf(stderr, "%s: %s\n", path, err);
      setae_scene_free(&sc);
    }
    setae_material_free(&m);
  }
  return sc;
}

static setae_solver *run(const setae_scene *sc, int direct, double rtol, size_t n,
                         const double *t) {
  setae_solver *sv = NULL;
  int st = setae_solver_create(sc, &sv);
  st = st ? st : setae_solver_set_rtol(sv, rtol);
  st = st ? st : setae_solver_set_direct_unloading(sv, direct);
  st = st ? st : setae_solver_set_merge_tol(sv, 0); /* the same material in both runs */
  st = st ? st : (t ? setae_solver_set_output_times(sv, n, t) : 0);
  st = st ? st : setae_solver_run(sv);
  if (st) {
    fprintf(stderr, "run failed: %s\n", sv ? setae_solver_message(sv) : setae_strerror(st));
    setae_solver_free(&sv);
  }
  return sv;
}

static double rel(double a, double b) { return fabs(a - b) / fabs(b); }

static void compare(const char *dir, const char *file, const char *mat) {
  setae_scene *sc = load(dir, file, mat);
  CHECK(sc != NULL);
  if (!sc) return;
  /* the output times: 300 over [0, 1.05 t_end] (past the end: the detached rows too) */
  setae_solver *a = run(sc, 1, 1e-6, 0, NULL);
  CHECK(a != NULL);
  if (!a) {
    setae_scene_free(&sc);
    return;
  }
  const setae_summary *A = setae_solver_summary(a);
  CHECK(A->direct_unloading == 1 && A->detached && A->closed_form_unloading);
  enum { NT = 300 };
  double t[NT];
  for (int k = 0; k < NT; k++) t[k] = 1.05 * A->t_end * (double)k / (NT - 1);
  setae_solver *d = run(sc, 1, 1e-6, NT, t), *b = run(sc, 0, 1e-11, NT, t);
  CHECK(d && b);
  if (d && b) {
    const setae_summary *D = setae_solver_summary(d), *B = setae_solver_summary(b);
    CHECK(B->direct_unloading == 0 && B->unknowns > 1);
    const double e[4] = {rel(D->t_inc, B->t_inc), rel(D->Q_pulloff, B->Q_pulloff),
                         rel(D->t_pulloff, B->t_pulloff), rel(D->t_end, B->t_end)};
    for (int q = 0; q < 4; q++) CHECK(e[q] <= 1e-8);
    CHECK(D->pulloff_at_kink == B->pulloff_at_kink);
    CHECK(D->t_inc == A->t_inc && D->Q_pulloff == A->Q_pulloff && D->t_end == A->t_end);
    /* the output rows, matched by time (event rows differ in number only if the events do) */
    const setae_row *rd = setae_solver_rows(d), *rb = setae_solver_rows(b);
    const size_t nd = setae_solver_nrows(d), nb = setae_solver_nrows(b);
    double sq = 0, sa = 0, worst = 0;
    for (size_t k = 0; k < nb; k++) {
      sq = fmax(sq, fabs(rb[k].Q));
      sa = fmax(sa, rb[k].a);
    }
    size_t j = 0, matched = 0;
    for (size_t k = 0; k < nd; k++) {
      if (rd[k].is_event) continue;
      while (j < nb && (rb[j].is_event || rb[j].t < rd[k].t)) j++;
      if (j >= nb || rb[j].t != rd[k].t) continue;
      matched++;
      /* a = sqrt(s) near detachment amplifies the error of s ~ 0 */
      if (rb[j].a < 1e-3 * sa) continue;
      worst = fmax(worst, fmax(fabs(rd[k].Q - rb[j].Q) / sq, fabs(rd[k].a - rb[j].a) / sa));
      CHECK(rd[k].phase == rb[j].phase || fabs(rd[k].t - B->t_inc) < 1e-6 * B->t_inc);
    }
    CHECK(matched == NT);
    CHECK(worst <= 1e-8);
    printf("%-28s %-22s t_inc %.1e Q_off %.1e t_off %.1e t_end %.1e rows %.1e; %ld vs %ld evals\n",
           file, mat ? mat : "(scene's)", e[0], e[1], e[2], e[3], worst, D->residual_evals,
           B->residual_evals);
  }
  setae_solver_free(&a);
  setae_solver_free(&d);
  setae_solver_free(&b);
  setae_scene_free(&sc);
}

/* one handle over a sweep of V: the summaries of fresh handles, bitwise */
static void reuse(const char *dir) {
  setae_scene *sc = load(dir, "schapery_standard_solid.ini", NULL);
  CHECK(sc != NULL);
  if (!sc) return;
  setae_solver *h = NULL;
  CHECK(setae_solver_create(sc, &h) == SETAE_OK);
  CHECK(setae_solver_set_summary_only(h, 1) == SETAE_OK);
  for (int k = 0; k < 5 && h; k++) {
    setae_protocol *p = NULL;
    CHECK(setae_protocol_create_step_hold_retract(SETAE_CONTROL_DISPLACEMENT, 0.02, 20,
                                                  0.001 * (1 + 0.5 * k), &p) == SETAE_OK);
    CHECK(setae_scene_set_protocol(sc, p) == SETAE_OK);
    setae_protocol_free(&p);
    CHECK(setae_solver_set_scene(h, sc) == SETAE_OK);
    CHECK(setae_solver_summary(h) == NULL); /* the old results are gone */
    setae_solver *f = NULL;
    CHECK(setae_solver_create(sc, &f) == SETAE_OK);
    CHECK(setae_solver_set_summary_only(f, 1) == SETAE_OK);
    CHECK(setae_solver_run(h) == SETAE_OK && setae_solver_run(f) == SETAE_OK);
    const setae_summary *H = setae_solver_summary(h), *F = setae_solver_summary(f);
    CHECK(H && F && memcmp(H, F, sizeof *H) == 0);
    setae_solver_free(&f);
  }
  CHECK(setae_solver_set_scene(h, NULL) == SETAE_ERR_INVALID);
  setae_solver_free(&h);
  setae_scene_free(&sc);
}

/* p_c = 1e20: incubation never ends; the direct unloading gives up and IDA's failure is the
 * run's */
static void fallback(const char *dir) {
  setae_scene *sc = load(dir, "schapery_winkler.ini", NULL);
  CHECK(sc && setae_scene_set_adhesion_schapery(sc, 1e20) == SETAE_OK);
  setae_solver *sv = NULL;
  CHECK(sc && setae_solver_create(sc, &sv) == SETAE_OK);
  if (sv) {
    CHECK(setae_solver_run(sv) == SETAE_ERR_SOLVER);
    CHECK(strstr(setae_solver_message(sv), "IDA") != NULL);
    CHECK(setae_solver_summary(sv) == NULL && setae_solver_nrows(sv) == 0);
  }
  setae_solver_free(&sv);
  setae_scene_free(&sc);
}

/* dG/dx1 of the closed form against central differences of G (two terms: one slow and large,
 * expanded in the Taylor branch, one fast) */
static void dG_closed_form(void) {
  const double tau[2] = {2, 0.3}, rtau[2] = {0.5, 1 / 0.3}, h[2] = {0.5, 0.25}, th[2] = {8, 0.9};
  double D[2], eX[2], eK[2];
  unsigned char sl[2];
  const setae_cf_memory c = {2, tau, rtau, h, th, 0.25, -0.002, D, eX, eK, sl};
  const double dsets[2][2] = {{0.012, 0.01}, {0.5, 0.0}};
  double worst = 0;
  int n = 0;
  for (int j = 0; j < 2; j++)
    for (int k = 0; k < 40; k++) {
      const double x1 = j ? 0.05 + 0.02 * k : 0.5 + 0.3 * k, p0 = j ? 1e-4 : 0.004 + 2e-4 * k;
      const double e = 1e-5 * x1;
      double dG, x0 = NAN;
      const double G = setae_cf_schapery_G_dx(&c, p0, dsets[j], x1, &x0, NAN, &dG);
      const double fd = (setae_cf_schapery_G(&c, p0, dsets[j], x1 + e, NULL, NAN) -
                         setae_cf_schapery_G(&c, p0, dsets[j], x1 - e, NULL, NAN)) / (2 * e);
      /* the same G with the onset cached, and from a start elsewhere */
      CHECK(setae_cf_schapery_G(&c, p0, dsets[j], x1, &x0, NAN) == G);
      CHECK(fabs(setae_cf_schapery_G(&c, p0, dsets[j], x1, NULL, 0.5 * x1) - G) <= 1e-14 * G);
      if (G > 0) {
        worst = fmax(worst, fabs(dG - fd) / fabs(fd));
        n++;
      }
    }
  CHECK(n > 40 && worst <= 1e-8);
  printf("dG/dx1 against central differences: %d points, worst %.1e\n", n, worst);
}

int main(int argc, char **argv) {
  const char *dir = argc > 1 ? argv[1] : "models";
  dG_closed_form();
  compare(dir, "schapery_standard_solid.ini", NULL);
  compare(dir, "schapery_winkler.ini", NULL);
  compare(dir, "schapery_standard_solid.ini", "acrylic_psa_10term.ini");
  compare(dir, "schapery_winkler.ini", "pdms_8term.ini");
  reuse(dir);
  fallback(dir);
  CHECK_DONE();
}
