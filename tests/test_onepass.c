/* test_onepass.c: the one-pass run (issue 12, part 2). A step-hold-retract scene without t_stop
 * runs to detachment, and its equally spaced output times over [0, t_end] are only known at the
 * end: the rows are then evaluated after the integration from the stored step polynomials (and
 * the closed forms of the loading stage). Checked against a run given the same times explicitly
 * (setae_solver_set_output_times, rows evaluated during the integration from IDA's own dense
 * output): the same times, phases and event rows, the values to roundoff (well below rtol), and
 * the summary bitwise. The summary-only run stores no rows and gives the same summary bitwise. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "setae/error.h"
#include "setae/io.h"
#include "setae/scene.h"
#include "setae/solver.h"
#include "testkit.h"
#include "util/grid.h"

/* variants of the integration, applied to every solver of a case */
typedef struct {
  int cf_loading, cf_unloading, event_rows;
  double rtol;
} variant;

static setae_solver *make(const setae_scene *sc, const variant *v) {
  setae_solver *sv = NULL;
  int st = setae_solver_create(sc, &sv);
  st = st ? st : setae_solver_set_rtol(sv, v->rtol);
  st = st ? st : setae_solver_set_closed_form_loading(sv, v->cf_loading);
  st = st ? st : setae_solver_set_closed_form_unloading(sv, v->cf_unloading);
  st = st ? st : setae_solver_set_event_rows(sv, v->event_rows);
  if (st) setae_solver_free(&sv);
  return sv;
}

static int run_ok(setae_solver *sv, const char *what) {
  int st = setae_solver_run(sv);
  if (st) fprintf(stderr, "%s: %s: %s\n", what, setae_strerror(st), setae_solver_message(sv));
  return st == SETAE_OK;
}

/* bitwise equality of two doubles (NaN equal to NaN) */
static int same(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

static int same_summary(const setae_summary *a, const setae_summary *b) {
  const double va[] = {a->t_m, a->Q_m, a->t_inc, a->Q_inc, a->t_pulloff, a->Q_pulloff,
                       a->delta_pulloff, a->a_pulloff, a->t_end, a->delta_end, a->dt_end,
                       a->t_last, a->t_tail, a->dt_pulloff};
  const double vb[] = {b->t_m, b->Q_m, b->t_inc, b->Q_inc, b->t_pulloff, b->Q_pulloff,
                       b->delta_pulloff, b->a_pulloff, b->t_end, b->delta_end, b->dt_end,
                       b->t_last, b->t_tail, b->dt_pulloff};
  for (size_t k = 0; k < sizeof va / sizeof *va; k++)
    if (!same(va[k], vb[k])) return 0;
  return a->steps == b->steps && a->residual_evals == b->residual_evals &&
         a->events == b->events && a->detached == b->detached &&
         a->pulloff_at_kink == b->pulloff_at_kink && memcmp(a, b, sizeof *a) == 0;
}

/* the largest |x| of a column over the rows, the scale its differences are measured on */
static double col_scale(const setae_row *r, size_t n, int col) {
  double s = 0;
  for (size_t k = 0; k < n; k++) {
    const double x = col == 0 ? r[k].delta : (col == 1 ? r[k].a : r[k].Q);
    if (isfinite(x)) s = fmax(s, fabs(x));
  }
  return s > 0 ? s : 1;
}

static void one_case(const char *dir, const char *file, const variant *v) {
  char path[1024], err[512];
  snprintf(path, sizeof path, "%s/%s", dir, file);
  setae_scene *sc = NULL;
  if (setae_scene_load(path, &sc, err, sizeof err)) {
    fprintf(stderr, "%s\n", err);
    CHECK(0);
    return;
  }
  const size_t n_out = setae_scene_output_n(sc);
  CHECK(isnan(setae_scene_t_stop(sc))); /* the case this test is about: the end is detachment */
  setae_solver *a = make(sc, v), *b = make(sc, v), *c = make(sc, v);
  CHECK(a && b && c);
  if (!(a && b && c) || !run_ok(a, file)) {
    CHECK(0);
    goto out;
  }
  const setae_summary *Sa = setae_solver_summary(a);
  const size_t na = setae_solver_nrows(a);
  const setae_row *ra = setae_solver_rows(a);
  CHECK(Sa->detached);
  /* the same times, given explicitly: t_last k/(n-1) as the solver spaces them (issue 21: the
   * double nearest to it, util/grid.h; test_roundtrip_output checks that rule itself) */
  double *t = xmalloc(n_out * sizeof *t);
  for (size_t k = 0; k < n_out; k++) t[k] = setae_grid_time(0, Sa->t_last, k, n_out);
  CHECK(setae_solver_set_output_times(b, n_out, t) == SETAE_OK);
  free(t);
  CHECK(setae_solver_set_summary_only(c, 1) == SETAE_OK);
  if (!run_ok(b, file) || !run_ok(c, file)) {
    CHECK(0);
    goto out;
  }
  const setae_summary *Sb = setae_solver_summary(b), *Sc = setae_solver_summary(c);
  const size_t nb = setae_solver_nrows(b);
  const setae_row *rb = setae_solver_rows(b);
  CHECK(same_summary(Sa, Sb));
  CHECK(same_summary(Sa, Sc));
  CHECK(setae_solver_nrows(c) == 0);
  CHECK(na == nb);
  /* every output time is reported, the last one at t_end */
  size_t nrow_out = 0;
  for (size_t k = 0; k < na; k++) nrow_out += !ra[k].is_event;
  CHECK(nrow_out == n_out);
  if (na == nb) {
    const double sd = col_scale(rb, nb, 0), sa = col_scale(rb, nb, 1), sq = col_scale(rb, nb, 2);
    double worst = 0;
    for (size_t k = 0; k < na; k++) {
      const setae_row *x = &ra[k], *y = &rb[k];
      CHECK(same(x->t, y->t) && x->phase == y->phase && x->is_event == y->is_event);
      if (x->is_event) { /* computed during the integration in both runs */
        CHECK(same(x->delta, y->delta) && same(x->a, y->a) && same(x->Q, y->Q));
        continue;
      }
      CHECK(isnan(x->delta) == isnan(y->delta));
      double e = fmax(fabs(x->Q - y->Q) / sq, fabs(x->a - y->a) / sa);
      if (isfinite(y->delta)) e = fmax(e, fabs(x->delta - y->delta) / sd);
      /* a = sqrt(s) at the detachment row amplifies the roundoff of s ~ 0 */
      if (!(y->a < 1e-6 * sa)) worst = fmax(worst, e);
    }
    /* the same polynomial, evaluated from its Taylor coefficients instead of IDA's divided
     * differences: agreement to roundoff, far below the tolerance */
    if (!(worst <= 1e-3 * v->rtol)) {
      fprintf(stderr, "%s: deferred rows differ from the explicit ones by %.3g (rtol %.3g)\n",
              file, worst, v->rtol);
      CHECK(0);
    }
    printf("%-32s cf %d/%d events %d rtol %.0e: %zu rows, worst relative difference %.2e\n",
           file, v->cf_loading, v->cf_unloading, v->event_rows, v->rtol, na, worst);
  }
  /* the rows of the deferred run are in time order, and the output rows span [0, t_end] */
  for (size_t k = 1; k < na; k++) CHECK(ra[k].t >= ra[k - 1].t);
  CHECK(na > 0 && ra[0].t == 0);
  for (size_t k = na; k-- > 0;)
    if (!ra[k].is_event) {
      CHECK(same(ra[k].t, Sa->t_end) || Sa->t_end != Sa->t_last);
      break;
    }
out:
  setae_solver_free(&a);
  setae_solver_free(&b);
  setae_solver_free(&c);
  setae_scene_free(&sc);
}

/* A scene with a known end (t_stop): the summary-only run still matches the run with rows. */
static void known_end(const char *dir) {
  char path[1024], err[512];
  snprintf(path, sizeof path, "%s/%s", dir, "schapery_standard_solid.ini");
  setae_scene *sc = NULL;
  CHECK(setae_scene_load(path, &sc, err, sizeof err) == SETAE_OK);
  if (!sc) return;
  CHECK(setae_scene_set_output(sc, 51, 25.0) == SETAE_OK);
  variant v = {1, 1, 1, 1e-6};
  setae_solver *a = make(sc, &v), *c = make(sc, &v);
  CHECK(a && c && setae_solver_set_summary_only(c, 1) == SETAE_OK);
  if (a && c && run_ok(a, "t_stop") && run_ok(c, "t_stop summary")) {
    CHECK(setae_solver_nrows(a) > 51 && setae_solver_nrows(c) == 0);
    CHECK(same_summary(setae_solver_summary(a), setae_solver_summary(c)));
    CHECK(!setae_solver_summary(c)->detached);
    /* one handle run again (rows back on) gives the same results */
    CHECK(setae_solver_set_summary_only(c, 0) == SETAE_OK);
    CHECK(run_ok(c, "rerun") && setae_solver_nrows(c) == setae_solver_nrows(a));
    CHECK(same_summary(setae_solver_summary(a), setae_solver_summary(c)));
  }
  setae_solver_free(&a);
  setae_solver_free(&c);
  setae_scene_free(&sc);
}

int main(int argc, char **argv) {
  const char *dir = argc > 1 ? argv[1] : "models";
  static const char *const files[] = {"schapery_standard_solid.ini", "schapery_winkler.ini",
                                      "pc_winkler.ini", "winkler_slp.ini", "winkler_none.ini",
                                      "fibrillar_force_slp.ini", "fibrillar_force_creep.ini",
                                      "fig2_eps1_1.ini", "fibrillar_step.ini"};
  const variant vs[] = {{1, 1, 1, 1e-6}, {0, 1, 1, 1e-8}, {1, 0, 0, 1e-6}};
  for (size_t f = 0; f < sizeof files / sizeof *files; f++)
    for (size_t k = 0; k < sizeof vs / sizeof *vs; k++) one_case(dir, files[f], &vs[k]);
  CHECK(setae_solver_set_summary_only(NULL, 1) == SETAE_ERR_INVALID);
  known_end(dir);
  CHECK_DONE();
}
