/* fit_section6.c: the paper's Section 6 recommendation as a worked example (issue 11): one
 * synthetic "experiment" (the Schapery scene models/schapery_standard_solid.ini, two retraction
 * speeds, Gaussian noise) fitted by both detachment criteria, SLP and Schapery, each speed
 * alone and both together, with the material known (from DMA) and with rho, tau free.
 * A model is rejected by the data when chi^2/dof exceeds 1 + 3 sqrt(2/dof) (three standard
 * deviations of chi^2/dof under the model, the noise sigma being known); separate fits of the
 * two speeds are also compared by z = |p_slow - p_fast| / sqrt(se_slow^2 + se_fast^2), since a
 * rate-independent criterion fitted to a rate-dependent experiment needs a different
 * parameter at each speed.
 * A program, not a test. Usage:
 *   setae_fit_section6 MODELS_DIR OUT.csv CURVES.csv [CURVE_DIR]
 * writes the fits (OUT.csv), the data with both joint fits (CURVES.csv, for the figure) and,
 * with CURVE_DIR, the two experiments as t,Q,sigma files and their scenes for both criteria
 * (CURVE_DIR/{schapery,slp}_{slow,fast}.ini: the README's worked example). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include "setae/error.h"
#include "setae/fit.h"
#include "setae/io.h"
#include "setae/scene.h"
#include "setae/solver.h"

#define NPT 200
#define NOISE 0.005 /* sigma = NOISE max |Q| of the curve */

static const double speeds[2] = {2e-4, 2e-2}; /* eps1 = delta00/(V tau) = 50 and 0.5 */
static const char *speed_name[2] = {"slow", "fast"};

typedef struct {
  setae_scene *sc;
  setae_curve c;
  double t[NPT], Q[NPT], sigma[NPT], Q0[NPT];
} experiment;

static int die(const char *what, const char *msg) {
  fprintf(stderr, "setae_fit_section6: %s: %s\n", what, msg);
  return 1;
}

/* the run of sc at times t (rtol 1e-11): Q, and t_m, t_end */
static int run_at(const setae_scene *sc, size_t n, const double *t, double *Q, double *t_m,
                  double *t_end) {
  setae_solver *sv = NULL;
  int st = setae_solver_create(sc, &sv);
  if (st == SETAE_OK) st = setae_solver_set_rtol(sv, 1e-11);
  if (st == SETAE_OK) st = setae_solver_set_event_rows(sv, 0);
  if (st == SETAE_OK && n) st = setae_solver_set_output_times(sv, n, t);
  if (st == SETAE_OK) st = setae_solver_run(sv);
  if (st == SETAE_OK) {
    const setae_summary *S = setae_solver_summary(sv);
    if (t_m) *t_m = S->t_m;
    if (t_end) *t_end = S->t_end;
    size_t nr = setae_solver_nrows(sv);
    const setae_row *r = setae_solver_rows(sv);
    for (size_t k = 0; k < n; k++) Q[k] = k < nr ? r[k].Q : 0.0;
  }
  setae_solver_free(&sv);
  return st;
}

/* chi^2 of the curves in mask (1 slow, 2 fast) for scenes sc[] with key = v */
static double chi2_at(setae_scene *const sc[2], const experiment ex[2], int mask,
                      const char *key, double v) {
  double chi2 = 0, Qm[NPT];
  char err[300];
  const char *keys[1] = {key};
  for (int i = 0; i < 2; i++) {
    if (!(mask & (1 << i))) continue;
    if (setae_fit_model(sc[i], &ex[i].c, 1, keys, &v, 1e-10, Qm, err, sizeof err)) return NAN;
    for (int k = 0; k < NPT; k++) {
      double r = (Qm[k] - ex[i].Q[k]) / ex[i].sigma[k];
      chi2 += r * r;
    }
  }
  return chi2;
}

typedef struct {
  const char *model, *material;
  int curves; /* 1 slow, 2 fast, 3 both */
  size_t p;
  const char *keys[3];
  setae_scene_fit_result r;
  int st;
} fit_case;

int main(int argc, char **argv) {
  if (argc < 4) {
    fprintf(stderr, "usage: setae_fit_section6 MODELS_DIR OUT.csv CURVES.csv [CURVE_DIR]\n");
    return 2;
  }
  char path[1024], err[512];
  snprintf(path, sizeof path, "%s/schapery_standard_solid.ini", argv[1]);
  setae_scene *truth = NULL;
  if (setae_scene_load(path, &truth, err, sizeof err) != SETAE_OK) return die(path, err);
  double pc_true, rho, tau;
  setae_scene_get_param(truth, "adhesion.p_c", &pc_true, err, sizeof err);
  setae_scene_get_param(truth, "material.rho", &rho, err, sizeof err);
  setae_scene_get_param(truth, "material.tau", &tau, err, sizeof err);

  /* the experiments: the unloading of the true scene at each speed, NPT points over
   * (t_m, t_m + 1.15 (t_end - t_m)], noise of NOISE max|Q| (seed 6) */
  experiment ex[2];
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  if (!rng) return die("gsl_rng_alloc", "out of memory");
  gsl_rng_set(rng, 6);
  for (int i = 0; i < 2; i++) {
    ex[i].sc = NULL;
    if (setae_scene_load(path, &ex[i].sc, err, sizeof err) != SETAE_OK) return die(path, err);
    if (setae_scene_set_param(ex[i].sc, "protocol.V", speeds[i], err, sizeof err))
      return die("protocol.V", err);
    double t_m, t_end;
    if (run_at(ex[i].sc, 0, NULL, NULL, &t_m, &t_end)) return die("truth run", speed_name[i]);
    for (int k = 0; k < NPT; k++) ex[i].t[k] = t_m + 1.15 * (t_end - t_m) * (k + 1.0) / NPT;
    if (run_at(ex[i].sc, NPT, ex[i].t, ex[i].Q0, NULL, NULL))
      return die("truth run", speed_name[i]);
    double qmax = 0;
    for (int k = 0; k < NPT; k++) qmax = fmax(qmax, fabs(ex[i].Q0[k]));
    for (int k = 0; k < NPT; k++) {
      ex[i].sigma[k] = NOISE * qmax;
      ex[i].Q[k] = ex[i].Q0[k] + gsl_ran_gaussian(rng, ex[i].sigma[k]);
    }
    ex[i].c = (setae_curve){SETAE_CURVE_T, NPT, ex[i].t, ex[i].Q, ex[i].sigma, "", ""};
    fprintf(stderr, "experiment %s: V = %g, eps1 = %g, t_m = %g, t_end = %g, max|Q| = %.4g\n",
            speed_name[i], speeds[i], 0.02 / (speeds[i] * tau), t_m, t_end, qmax);
  }
  gsl_rng_free(rng);
  if (argc > 4) {
    for (int i = 0; i < 2; i++) {
      snprintf(path, sizeof path, "%s/schapery_%s.csv", argv[4], speed_name[i]);
      FILE *f = fopen(path, "w");
      if (!f) return die(path, "cannot write");
      fprintf(f,
              "# A synthetic probe-tack pull-off curve (validation/bench/fit_section6.c): the "
              "scene\n# models/schapery_standard_solid.ini (p_c = %.10g, rho = %g, tau = %g) "
              "retracted at\n# V = %g (eps1 = %g), %d points after t_m, Gaussian noise of "
              "sigma = %g max|Q| (seed 6).\n",
              pc_true, rho, tau, speeds[i], 0.02 / (speeds[i] * tau), NPT, NOISE);
      fprintf(f, "t,Q,sigma\n");
      for (int k = 0; k < NPT; k++)
        fprintf(f, "%.10g,%.10g,%.4g\n", ex[i].t[k], ex[i].Q[k], ex[i].sigma[k]);
      if (fclose(f)) return die(path, "write error");
      /* the scenes of the experiment (the shipped ones at this speed), for both criteria */
      for (int m = 0; m < 2; m++) {
        char src[1024], comment[400], *text = NULL;
        size_t len = 0;
        const char *key[1] = {"protocol.V"};
        snprintf(src, sizeof src, "%s/%s_standard_solid.ini", argv[1], m ? "slp" : "schapery");
        snprintf(comment, sizeof comment,
                 "%s_standard_solid.ini retracted at V = %g (eps1 = %g): the scene of the\n"
                 "experiment schapery_%s.csv (written by validation/bench/fit_section6.c)",
                 m ? "slp" : "schapery", speeds[i], 0.02 / (speeds[i] * tau), speed_name[i]);
        if (setae_scene_edit(src, comment, 1, key, &speeds[i], &text, &len, err, sizeof err))
          return die(src, err);
        snprintf(path, sizeof path, "%s/%s_%s.ini", argv[4], m ? "slp" : "schapery",
                 speed_name[i]);
        f = fopen(path, "w");
        if (!f || fputs(text, f) == EOF || fclose(f)) return die(path, "cannot write");
        free(text);
      }
    }
  }

  /* the SLP twins of the experiments' scenes (law slp, the same everything else) */
  setae_scene *slp[2];
  for (int i = 0; i < 2; i++) {
    slp[i] = NULL;
    snprintf(path, sizeof path, "%s/schapery_standard_solid.ini", argv[1]);
    if (setae_scene_load(path, &slp[i], err, sizeof err) != SETAE_OK) return die(path, err);
    if (setae_scene_set_param(slp[i], "protocol.V", speeds[i], err, sizeof err) ||
        setae_scene_set_adhesion_slp(slp[i], 0.01) != SETAE_OK)
      return die("slp scene", err);
  }

  /* a global look first: chi^2/dof of each one-parameter model over a log grid of its
   * parameter (p_c or dl_max from 1e-4 to 0.1, 97 values), each speed and both; the local fits
   * below start from the grid's best value */
  double best[2][4];
  snprintf(path, sizeof path, "%s.scan.csv", argv[2]);
  FILE *sf = fopen(path, "w");
  if (!sf) return die(path, "cannot write");
  fprintf(sf, "model,value,chi2dof_slow,chi2dof_fast,chi2dof_both\n");
  for (int m = 0; m < 2; m++) {
    setae_scene *const *scn = m == 0 ? (setae_scene *const[2]){ex[0].sc, ex[1].sc} : slp;
    const char *key = m == 0 ? "adhesion.p_c" : "adhesion.dl_max";
    double bc[4] = {INFINITY, INFINITY, INFINITY, INFINITY};
    for (int g = 0; g <= 96; g++) {
      const double v = 1e-4 * pow(10.0, 3.0 * g / 96.0);
      double c[4] = {0, chi2_at(scn, ex, 1, key, v), chi2_at(scn, ex, 2, key, v), 0};
      c[3] = c[1] + c[2];
      fprintf(sf, "%s,%.6g,%.6g,%.6g,%.6g\n", m ? "slp" : "schapery", v, c[1] / (NPT - 1),
              c[2] / (NPT - 1), c[3] / (2 * NPT - 1));
      for (int q = 1; q < 4; q++)
        if (c[q] < bc[q]) {
          bc[q] = c[q];
          best[m][q] = v;
        }
    }
    fprintf(stderr, "%s grid: best %s slow %.4g (chi2/dof %.3g), fast %.4g (%.3g), both %.4g "
                    "(%.3g)\n", m ? "slp" : "schapery", key, best[m][1], bc[1] / (NPT - 1),
            best[m][2], bc[2] / (NPT - 1), best[m][3], bc[3] / (2 * NPT - 1));
  }
  if (fclose(sf)) return die(path, "write error");

  fit_case fc[] = {
      {"schapery", "known", 1, 1, {"adhesion.p_c"}, {0}, 0},
      {"schapery", "known", 2, 1, {"adhesion.p_c"}, {0}, 0},
      {"schapery", "known", 3, 1, {"adhesion.p_c"}, {0}, 0},
      {"slp", "known", 1, 1, {"adhesion.dl_max"}, {0}, 0},
      {"slp", "known", 2, 1, {"adhesion.dl_max"}, {0}, 0},
      {"slp", "known", 3, 1, {"adhesion.dl_max"}, {0}, 0},
      {"schapery", "free", 3, 3, {"adhesion.p_c", "material.rho", "material.tau"}, {0}, 0},
      {"slp", "free", 3, 3, {"adhesion.dl_max", "material.rho", "material.tau"}, {0}, 0},
  };
  const size_t nfc = sizeof fc / sizeof fc[0];
  FILE *out = fopen(argv[2], "w");
  if (!out) return die(argv[2], "cannot write");
  fprintf(out, "# setae_fit_section6: both criteria fitted to one Schapery experiment "
               "(validation/README.md, 'Section 6')\n");
  fprintf(out, "model,material,curves,param,estimate,se,chi2_dof,reject_above,fit,rejected,"
               "rms_slow_over_sigma,rms_fast_over_sigma,runs\n");
  for (size_t c = 0; c < nfc; c++) {
    int schap = !strcmp(fc[c].model, "schapery");
    setae_fit_set sets[2];
    size_t ns = 0;
    for (int i = 0; i < 2; i++)
      if (fc[c].curves & (1 << i)) sets[ns++] = (setae_fit_set){schap ? ex[i].sc : slp[i], &ex[i].c};
    /* starts: the grid's best p_c or dl_max for these curves, rho and tau x 1.5 */
    double start[3] = {best[schap ? 0 : 1][fc[c].curves], 1.5 * rho, 1.5 * tau};
    setae_scene_fit_options o = {0};
    o.weights = SETAE_FIT_WEIGHTS_SIGMA;
    o.max_iter = 200;
    fc[c].st = setae_fit_scenes(ns, sets, fc[c].p, fc[c].keys, start, &o, &fc[c].r);
    const setae_scene_fit_result *r = &fc[c].r;
    const double dof = (double)(r->n - r->p), lim = 1 + 3 * sqrt(2 / dof);
    fprintf(stderr, "%-8s material %-5s curves %-9s: %s\n", fc[c].model, fc[c].material,
            fc[c].curves == 3 ? "slow+fast" : speed_name[fc[c].curves - 1], r->message);
    double rs[2] = {NAN, NAN};
    for (size_t k = 0, i = 0; i < 2; i++)
      if (fc[c].curves & (1 << i)) rs[i] = r->rms_set[k++] / ex[i].sigma[0];
    /* a fit that ran off to a limit of the model still has its chi^2 there: the best the
     * model can do, which is what rejects it */
    const char *status = fc[c].st != SETAE_OK ? "failed"
                         : r->converged       ? "converged"
                                              : "ran off to a limit";
    for (size_t j = 0; j < fc[c].p; j++) {
      if (fc[c].st != SETAE_OK) {
        fprintf(out, "%s,%s,%d,%s,nan,nan,nan,%.4f,failed,failed,nan,nan,%zu\n", fc[c].model,
                fc[c].material, fc[c].curves, fc[c].keys[j], lim, r->runs);
        continue;
      }
      fprintf(out, "%s,%s,%d,%s,%.10g,%.4g,%.6g,%.4f,%s,%s,%.4f,%.4f,%zu\n", fc[c].model,
              fc[c].material, fc[c].curves, fc[c].keys[j], r->estimate[j], r->se[j],
              r->chi2_dof, lim, status, r->chi2_dof > lim ? "yes" : "no", rs[0], rs[1],
              r->runs);
      fprintf(stderr, "    %s = %.8g +- %.3g (%s), chi2/dof %.4g (reject above %.3f): %s\n",
              fc[c].keys[j], r->estimate[j], r->se[j], status, r->chi2_dof, lim,
              r->chi2_dof > lim ? "REJECTED" : "consistent");
    }
  }
  /* separate fits: the same parameter at both speeds? */
  for (int m = 0; m < 2; m++) {
    const fit_case *a = &fc[3 * m], *b = &fc[3 * m + 1];
    if (a->st || b->st || !a->r.converged || !b->r.converged) continue;
    double z = fabs(a->r.estimate[0] - b->r.estimate[0]) /
               sqrt(a->r.se[0] * a->r.se[0] + b->r.se[0] * b->r.se[0]);
    fprintf(out, "# %s: %s slow %.8g +- %.3g, fast %.8g +- %.3g: z = %.1f\n", a->model,
            a->keys[0], a->r.estimate[0], a->r.se[0], b->r.estimate[0], b->r.se[0], z);
    fprintf(stderr, "%s separate fits: %s slow %.8g, fast %.8g: z = %.1f\n", a->model,
            a->keys[0], a->r.estimate[0], b->r.estimate[0], z);
  }
  fprintf(out, "# truth: schapery p_c = %.10g, rho = %g, tau = %g; noise sigma = %g max|Q|\n",
          pc_true, rho, tau, NOISE);
  if (fclose(out)) return die(argv[2], "write error");

  /* the figure's data: the joint Schapery fit and the SLP fit of each speed alone (material
   * known) */
  FILE *cf = fopen(argv[3], "w");
  if (!cf) return die(argv[3], "cannot write");
  fprintf(cf, "curve,t,Q,sigma,Q_true,Q_schapery,Q_slp\n");
  for (int i = 0; i < 2; i++) {
    double qs[NPT], ql[NPT];
    if (setae_fit_model(ex[i].sc, &ex[i].c, 1, fc[2].keys, fc[2].r.estimate, 1e-10, qs, err,
                        sizeof err) ||
        setae_fit_model(slp[i], &ex[i].c, 1, fc[3 + i].keys, fc[3 + i].r.estimate, 1e-10, ql, err,
                        sizeof err))
      return die("model curve", err);
    for (int k = 0; k < NPT; k++)
      fprintf(cf, "%d,%.10g,%.10g,%.4g,%.10g,%.10g,%.10g\n", i, ex[i].t[k], ex[i].Q[k],
              ex[i].sigma[k], ex[i].Q0[k], qs[k], ql[k]);
  }
  if (fclose(cf)) return die(argv[3], "write error");
  for (int i = 0; i < 2; i++) {
    setae_scene_free(&ex[i].sc);
    setae_scene_free(&slp[i]);
  }
  setae_scene_free(&truth);
  return 0;
}
