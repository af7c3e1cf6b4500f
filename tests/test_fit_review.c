/* test_fit_review.c: edge cases of the scene fit found in review (setae/fit.h, setae/io.h):
 * the statistics of a parameter the data do not depend on, Q(delta) points at knots, and the
 * scene editor on INI inputs it must not get wrong. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "io/scene_load.h"
#include "setae/error.h"
#include "setae/fit.h"
#include "setae/io.h"
#include "setae/scene.h"

static setae_scene *load(const char *dir, const char *name) {
  char path[1024], err[512];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  setae_scene *sc = NULL;
  if (setae_scene_load(path, &sc, err, sizeof err) != SETAE_OK) fprintf(stderr, "%s\n", err);
  return sc;
}

/* Data only during the hold (t < t_hold): Q does not depend on the retraction speed V at all,
 * so its column of J is zero, Cov_VV = 0 (gsl_multifit_nlinear_covar zeroes it). Its standard
 * error is then unbounded, not 0, it is flagged not identifiable, and no correlation with it is
 * a NaN. */
static void unused_parameter_should_not_get_se_zero(const char *dir) {
  setae_scene *sc = load(dir, "winkler_slp.ini");
  CHECK(sc != NULL);
  if (!sc) return;
  enum { N = 9 };
  double t[N], Q[N];
  for (int k = 0; k < N; k++) t[k] = 1.0 + k;
  setae_curve c = {SETAE_CURVE_T, N, t, Q, NULL, "", ""};
  const char *const k1[1] = {"foundation.k_inf"};
  const double v1[1] = {0.012};
  char err[300];
  CHECK(setae_fit_model(sc, &c, 1, k1, v1, 1e-10, Q, err, sizeof err) == SETAE_OK);
  const char *const keys[2] = {"foundation.k_inf", "protocol.V"};
  const double start[2] = {0.01, 0.02};
  setae_scene_fit_result r;
  int st = setae_fit_scene(sc, N, t, Q, 2, keys, start, NULL, &r);
  printf("unused V: st %d, %s; se %g %g corr %g\n", st, r.message, r.se[0], r.se[1], r.corr[1]);
  CHECK(st == SETAE_OK);
  CHECK_CLOSE(r.estimate[0], 0.012, 1e-6);
  CHECK(r.singular[1] == 1);
  CHECK(!(r.se[1] < INFINITY)); /* unbounded, never 0 */
  CHECK(!isnan(r.corr[1]) && !isnan(r.corr[2]) && !isnan(r.corr[3]));
  CHECK(isfinite(r.se[0]) && r.corr[0] == 1.0);
  setae_scene_free(&sc);
}

static const char scene_head[] =
    "[material]\nmodel = standard-solid\nrho = 0.1\ntau = 1\n"
    "[foundation]\ntype = winkler\nk_inf = 0.01\n"
    "[punch]\nshape = sphere\nR = 5\n"
    "[adhesion]\nlaw = slp\ndl_max = 0.06666666667\n[output]\nn = 11\n";

static setae_scene *table_scene(const char *points) {
  char text[1024], err[512];
  snprintf(text, sizeof text, "%s[protocol]\ntype = table\npoints = %s\n", scene_head, points);
  setae_scene *sc = NULL;
  if (setae_scene_load_mem("table.ini", text, strlen(text), &sc, err, sizeof err) != SETAE_OK)
    fprintf(stderr, "%s\n", err);
  return sc;
}

/* Q(delta) times on tables, by hand from the knots: a point at a knot maps to that knot (a
 * peak, the end of the table), a hold is skipped (its end is the start of the next piece),
 * several holds, negative deltas. */
static void delta_times_at_knots(void) {
  setae_scene *sc = table_scene("0:0, 5:0.1, 10:0.1, 20:-0.1");
  CHECK(sc != NULL);
  char err[300] = "";
  if (sc) {
    const double d[] = {0.0, 0.02, 0.1, 0.05, 0.0, -0.05, -0.1};
    const double want[] = {0.0, 1.0, 10.0, 12.5, 15.0, 17.5, 20.0};
    double t[7];
    int st = setae_fit_delta_times(sc, 7, d, t, err, sizeof err);
    if (st != SETAE_OK) fprintf(stderr, "delta times: %s\n", err);
    CHECK(st == SETAE_OK);
    for (int k = 0; st == SETAE_OK && k < 7; k++) CHECK_CLOSE(t[k], want[k], 1e-14);
    /* and the model runs to the point at the end of the table */
    double Qm[7];
    setae_curve c = {SETAE_CURVE_DELTA, 7, (double *)d, Qm, NULL, "", ""};
    st = setae_fit_model(sc, &c, 0, NULL, NULL, 1e-8, Qm, err, sizeof err);
    if (st != SETAE_OK) fprintf(stderr, "model: %s\n", err);
    CHECK(st == SETAE_OK);
    setae_scene_free(&sc);
  }
  /* two holds and a return: up, hold, up, hold, down to the end */
  sc = table_scene("0:0, 2:0.2, 4:0.2, 5:0.3, 8:0.3, 11:0");
  CHECK(sc != NULL);
  if (sc) {
    const double d[] = {0.1, 0.2, 0.25, 0.3, 0.2, 0.0};
    const double want[] = {1.0, 4.0, 4.5, 8.0, 9.0, 11.0};
    double t[6];
    int st = setae_fit_delta_times(sc, 6, d, t, err, sizeof err);
    if (st != SETAE_OK) fprintf(stderr, "delta times: %s\n", err);
    CHECK(st == SETAE_OK);
    for (int k = 0; st == SETAE_OK && k < 6; k++) CHECK_CLOSE(t[k], want[k], 1e-14);
    /* below the end of the table: never reached, one line naming the point */
    const double d2[] = {0.1, -0.01};
    err[0] = 0;
    CHECK(setae_fit_delta_times(sc, 2, d2, t, err, sizeof err) == SETAE_ERR_INVALID);
    CHECK(strstr(err, "point 2") != NULL && strchr(err, '\n') == NULL);
    setae_scene_free(&sc);
  }
}

/* One edit of rho (0.2) and V (0.03) on the scene text in: either the result loads and gives
 * the new rho, V and the old tau, k_inf, t_hold (never a wrong file), or a one-line error.
 * Returns 1 if edited, 0 if refused. */
static char last_err[600];

static int edit_case(const char *name, const char *in) {
  const char *const keys[2] = {"material.rho", "protocol.V"};
  const double vals[2] = {0.2, 0.03};
  char *text = NULL, err[600] = "";
  size_t len = 0;
  int st = setae_scene_edit_mem(name, in, strlen(in), "fitted", 2, keys, vals, &text, &len, err,
                                sizeof err);
  if (st != SETAE_OK) {
    printf("edit %s: refused: %s\n", name, err);
    CHECK(err[0] && strchr(err, '\n') == NULL && text == NULL);
    snprintf(last_err, sizeof last_err, "%s", err);
    return 0;
  }
  setae_scene *sc = NULL;
  char lerr[600];
  CHECK(setae_scene_load_mem(name, text, len, &sc, lerr, sizeof lerr) == SETAE_OK);
  if (sc) {
    const char *const other[] = {"material.tau", "foundation.k_inf", "protocol.t_hold",
                                 "material.rho", "protocol.V"};
    const double want[] = {1.0, 0.01, 10.0, 0.2, 0.03};
    for (int i = 0; i < 5; i++) {
      double v = NAN;
      CHECK(setae_scene_get_param(sc, other[i], &v, lerr, sizeof lerr) == SETAE_OK);
      if (!(fabs(v - want[i]) <= 1e-14 * want[i]))
        fprintf(stderr, "edit %s: %s = %.17g, want %.17g\n", name, other[i], v, want[i]);
      CHECK(fabs(v - want[i]) <= 1e-14 * want[i]);
    }
  }
  setae_scene_free(&sc);
  printf("edit %s: ok\n", name);
  free(text);
  return 1;
}

#define S_MAT "[material]\nmodel = standard-solid\nrho = 0.1\ntau = 1\n"
#define S_FND "[foundation]\ntype = winkler\nk_inf = 0.01\n"
#define S_PUN "[punch]\nshape = sphere\nR = 5\n"
#define S_PRO "[protocol]\ntype = step-hold-retract\ndelta_max = 0.1\nt_hold = 10\nV = 0.02\n"
#define S_ADH "[adhesion]\nlaw = slp\ndl_max = 0.06666666667\n[output]\nn = 11\n"

static void scene_editor_inputs(void) {
  CHECK(edit_case("plain", S_MAT S_FND S_PUN S_PRO S_ADH));
  CHECK(edit_case("inline", "[material]\nmodel = standard-solid\nrho = 0.1 ; c\ntau = 1 ; d\n"
                  S_FND S_PUN S_PRO S_ADH));
  CHECK(!edit_case("blanks", "[ material ]\nmodel = standard-solid\nrho = 0.1\ntau = 1\n"
            S_FND S_PUN S_PRO S_ADH));
  /* an input the loader refuses: its own error, with its own line numbers */
  CHECK(!edit_case("twice", S_MAT "rho = 0.1\n" S_FND S_PUN S_PRO S_ADH));
  CHECK(strstr(last_err, "twice:5: [material] rho: duplicate key (first set on line 3)"));
  CHECK(!edit_case("section twice", S_MAT S_FND S_PUN S_PRO S_ADH "[material]\nrho = 0.1\n"));
  CHECK(edit_case("crlf", "[material]\r\nmodel = standard-solid\r\nrho = 0.1\r\ntau = 1\r\n"
                  "[foundation]\r\ntype = winkler\r\nk_inf = 0.01\r\n"
                  S_PUN S_PRO "[adhesion]\r\nlaw = slp\r\ndl_max = 0.06666666667\r\n"
                  "[output]\r\nn = 11"));
  CHECK(edit_case("no newline", S_MAT S_FND S_PUN S_PRO S_ADH "# end"));
  CHECK(edit_case("continued", "[material]\nmodel = standard-solid\nrho =\n  0.1\ntau = 1\n"
                  S_FND S_PUN S_PRO S_ADH));
  CHECK(!edit_case("case", "[material]\nmodel = standard-solid\nRho = 0.1\ntau = 1\n"
            S_FND S_PUN S_PRO S_ADH));
  CHECK(edit_case("colon", "[material]\nmodel = standard-solid\nrho : 0.1\ntau = 1\n"
                  S_FND S_PUN S_PRO S_ADH));
  CHECK(edit_case("indented", "[material]\n  rho = 0.1\nmodel = standard-solid\ntau = 1\n"
                  S_FND S_PUN S_PRO S_ADH));
  CHECK(edit_case("blank in continuation", "[material]\nmodel = standard-solid\nrho =\n\n"
                  "  # c\n  0.1\ntau = 1\n" S_FND S_PUN S_PRO S_ADH));
  CHECK(edit_case("missing", "[material]\nmodel = standard-solid\ntau = 1\n"
                  S_FND S_PUN S_PRO S_ADH));
  /* issue 18, item 2: a NUL byte hides nothing from the editor either. The text after it (a
   * comment line's NUL, padding, then more scene) used to be cut off and the rest written back
   * as the fitted file; the input is refused as the loader refuses it, naming its line. */
  {
    static const char head[] = S_MAT S_FND S_PUN S_PRO S_ADH "# fitted\0";
    static const char tail[] = "         \n[solver]\nrtol = 1e-3\n";
    char in[sizeof head + sizeof tail];
    memcpy(in, head, sizeof head - 1);
    memcpy(in + sizeof head - 1, tail, sizeof tail - 1);
    const char *const keys[1] = {"material.rho"};
    const double vals[1] = {0.2};
    char *text = NULL, err[600] = "";
    size_t len = 0;
    int st = setae_scene_edit_mem("nul", in, sizeof head + sizeof tail - 2, "fitted", 1, keys,
                                  vals, &text, &len, err, sizeof err);
    printf("edit nul: %d: %s\n", st, err);
    CHECK(st != SETAE_OK && text == NULL && strstr(err, "nul:21:") && strstr(err, "NUL byte"));
    free(text);
  }
}

/* Weights so small that the weighted residuals overflow (sigma = 1e-310, a valid sigma > 0):
 * never SETAE_OK with a converged fit and a non-finite number to print. */
static void tiny_sigma_should_not_print_inf(const char *dir) {
  setae_scene *sc = load(dir, "winkler_slp.ini");
  CHECK(sc != NULL);
  if (!sc) return;
  enum { N = 9 };
  double t[N], Q[N], sg[N];
  for (int k = 0; k < N; k++) {
    t[k] = 1.0 + k;
    sg[k] = 1e-310;
  }
  setae_curve c = {SETAE_CURVE_T, N, t, Q, sg, "", ""};
  const char *const k1[1] = {"foundation.k_inf"};
  const double v1[1] = {0.012};
  char err[300];
  CHECK(setae_fit_model(sc, &c, 1, k1, v1, 1e-10, Q, err, sizeof err) == SETAE_OK);
  setae_fit_set set = {sc, &c};
  const double start[1] = {0.01};
  setae_scene_fit_result r;
  int st = setae_fit_scenes(1, &set, 1, k1, start, NULL, &r);
  printf("tiny sigma: st %d conv %d, %s; est %g se %g rms_w %g chi2 %g\n", st, r.converged,
         r.message, r.estimate[0], r.se[0], r.rms_scaled, r.chi2_dof);
  if (st == SETAE_OK && r.converged) {
    CHECK(isfinite(r.estimate[0]) && isfinite(r.se[0]) && isfinite(r.rms_scaled) &&
          isfinite(r.chi2_dof) && isfinite(r.rms));
  }
  setae_scene_free(&sc);
}

int main(int argc, char **argv) {
  const char *dir = argc > 1 ? argv[1] : "models";
  unused_parameter_should_not_get_se_zero(dir);
  delta_times_at_knots();
  scene_editor_inputs();
  tiny_sigma_should_not_print_inf(dir);
  CHECK_DONE();
}
