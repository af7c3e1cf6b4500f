/* formulas_map.c: validity maps of the Section 5 formulas (issue 13): the relative error of
 * eqs. 69, 85 (E8 below the threshold), 87 and 89 against the converged solver over
 * (eps1, pbar_c/delta00), for rho in {0.01, 0.1, 0.5} and three materials (the standard solid and
 * the shipped 8- and 20-term Prony series, their weights scaled to each rho), next to the error
 * the criterion of setae/formulas.h predicts; and the convergence orders in eps1 as rho -> 0,
 * rho -> 1 and for the Prony materials. A program, not a test (a benchmark figure).
 *
 * Usage: setae_formulas_map MODELS_DIR OUTDIR [step]
 *   writes OUTDIR/formulas_map_<material>_rho<rho>.csv (gnuplot grid blocks, one per P),
 *   OUTDIR/formulas_map_orders.csv and OUTDIR/formulas_map_agreement.csv; progress on stderr.
 *   step: the grid step in decades (default 0.25). Two threads (pthreads). Long dwell:
 *   t_m = 40 tau_max (Psi(t_m) - 1 <= (1/rho - 1) e^-40), so the maps show the rate effect only. */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "setae/error.h"
#include "setae/formulas.h"
#include "setae/io.h"
#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/scene.h"

static const double KK = 0.02, RR = 3.0, D00 = 0.05; /* N/mm^3, mm, mm */

enum { NMAT = 3 };
static const char *mat_name[NMAT] = {"standard_solid", "pdms_8term", "broad_20term"};
static setae_material *base_mat[NMAT]; /* prony weights of the file (the standard solid: NULL) */

/* the material of kind k scaled to rho: the standard solid with tau_R = 1 s, or the Prony file's
 * weights times c with 1/(1 + c sum g) = rho (the spectrum's shape and tau_R kept) */
static setae_material *material_at(int k, double rho) {
  setae_material *m = NULL;
  if (k == 0) {
    if (setae_material_create_standard_solid(rho, 1.0, &m)) return NULL;
    return m;
  }
  const setae_material *b = base_mat[k];
  size_t n = setae_material_nterms(b);
  const double *g = setae_material_g(b), *tau = setae_material_tau(b);
  double sg = 0;
  for (size_t i = 0; i < n; i++) sg += g[i];
  double *gs = malloc(n * sizeof *gs);
  if (!gs) return NULL;
  for (size_t i = 0; i < n; i++) gs[i] = g[i] * (1 / rho - 1) / sg;
  int st = setae_material_create_prony(n, gs, tau, &m);
  free(gs);
  return st ? NULL : m;
}

static double tau_max(const setae_material *m) { return setae_material_tau(m)[0]; }

/* the formulas we map */
enum { NF = 8 };
static const setae_formula_id FID[NF] = {SETAE_FORMULA_EQ69, SETAE_FORMULA_EQ85,
                                         SETAE_FORMULA_E8,   SETAE_FORMULA_EQ87,
                                         SETAE_FORMULA_EQ89, SETAE_FORMULA_EQ89_69,
                                         SETAE_FORMULA_EQ61, SETAE_FORMULA_EQ86};
static const char *fcol[NF] = {"69", "85", "E8", "87", "89", "89_69", "61", "86"};

typedef struct {
  int mat;
  double rho, eps1, P;
  /* results */
  int ok;
  setae_formulas_params par;
  double err[NF], pred[NF], conv[NF];
  int verdict[NF];
} point_t;

static int run_point(point_t *pt, const setae_material *m, int check) {
  setae_formulas_params q;
  /* V from eps1 = delta00/(V tau_R): tau_R from the material */
  if (setae_formulas_params_set(m, SETAE_ADHESION_SCHAPERY, KK, RR, D00, 1.0, 1.0, 1.0, &q))
    return 1;
  const double V = D00 / (pt->eps1 * q.tau_R), tm = 40 * tau_max(m);
  setae_scene *sc = NULL;
  setae_protocol *pr = NULL;
  setae_formulas *f = NULL;
  int st = setae_scene_create(&sc);
  st = st ? st : setae_scene_set_material(sc, m);
  st = st ? st : setae_scene_set_winkler(sc, KK);
  st = st ? st : setae_scene_set_sphere(sc, RR);
  st = st ? st
          : setae_protocol_create_step_hold_retract(SETAE_CONTROL_DISPLACEMENT, D00, tm, V, &pr);
  st = st ? st : setae_scene_set_protocol(sc, pr);
  st = st ? st : setae_scene_set_adhesion_schapery(sc, pt->P * D00 * KK);
  st = st ? st : setae_scene_set_output(sc, 2, NAN);
  st = st ? st : setae_formulas_create(sc, &f);
  st = st ? st : setae_formulas_set_rtol(f, 1e-10, check ? 1e-12 : 0);
  st = st ? st : setae_formulas_set_curves(f, 0);
  st = st ? st : setae_formulas_run(f);
  if (!st) {
    pt->par = *setae_formulas_get_params(f);
    const setae_formula_row *r = setae_formulas_rows(f);
    for (int k = 0; k < NF; k++) {
      pt->err[k] = r[FID[k]].rel_diff;
      pt->pred[k] = r[FID[k]].predicted;
      pt->conv[k] = r[FID[k]].convergence;
      pt->verdict[k] = (int)r[FID[k]].verdict;
    }
  } else {
    fprintf(stderr, "formulas_map: %s rho %g eps1 %g P %g failed: %s\n", mat_name[pt->mat],
            pt->rho, pt->eps1, pt->P, f ? setae_formulas_message(f) : setae_strerror(st));
  }
  pt->ok = !st;
  setae_formulas_free(&f);
  setae_protocol_free(&pr);
  setae_scene_free(&sc);
  return st != 0;
}

/* ---- the work queue (two threads) ---- */
typedef struct {
  point_t *pts;
  size_t n, next, done;
  int check;
  setae_material **mats; /* per point (shared, read-only) */
  pthread_mutex_t mu;
  clock_t c0;
} queue_t;

static void *worker(void *vp) {
  queue_t *q = vp;
  for (;;) {
    pthread_mutex_lock(&q->mu);
    size_t i = q->next++;
    pthread_mutex_unlock(&q->mu);
    if (i >= q->n) break;
    run_point(&q->pts[i], q->mats[i], q->check);
    pthread_mutex_lock(&q->mu);
    size_t d = ++q->done;
    if (d % 100 == 0 || d == q->n)
      fprintf(stderr, "formulas_map: %zu/%zu points\n", d, q->n);
    pthread_mutex_unlock(&q->mu);
  }
  return NULL;
}

static void run_all(point_t *pts, setae_material **mats, size_t n, int check) {
  queue_t q = {pts, n, 0, 0, check, mats, PTHREAD_MUTEX_INITIALIZER, clock()};
  pthread_t th[2];
  int started[2] = {0, 0};
  for (int k = 0; k < 2; k++) started[k] = pthread_create(&th[k], NULL, worker, &q) == 0;
  if (!started[0] && !started[1]) worker(&q);
  for (int k = 0; k < 2; k++)
    if (started[k]) pthread_join(th[k], NULL);
}

static FILE *open_out(const char *dir, const char *name) {
  char path[4096];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  FILE *f = fopen(path, "w");
  if (!f) {
    fprintf(stderr, "formulas_map: cannot write %s\n", path);
    exit(1);
  }
  return f;
}

static void header(FILE *f) {
  fprintf(f, "log10_eps1,log10_P,eps1,P,rho,etaD0,mu_inc,mu_end,dwell");
  for (int k = 0; k < NF; k++) fprintf(f, ",err_%s,pred_%s,verdict_%s", fcol[k], fcol[k], fcol[k]);
  fprintf(f, ",conv_69,conv_85,conv_89\n");
}

static void row(FILE *f, const point_t *p) {
  fprintf(f, "%.4f,%.4f,%.6g,%.6g,%g,%.6e,%.6e,%.6e,%.3e", log10(p->eps1), log10(p->P), p->eps1,
          p->P, p->rho, p->par.etaD0, p->par.mu_inc, p->par.mu_end, p->par.dwell);
  for (int k = 0; k < NF; k++)
    fprintf(f, ",%.6e,%.6e,%d", p->ok ? p->err[k] : NAN, p->ok ? p->pred[k] : NAN,
            p->ok ? p->verdict[k] : -1);
  fprintf(f, ",%.3e,%.3e,%.3e\n", p->conv[0], p->conv[1], p->conv[4]);
}

/* the class of an error: 0 holds (<= 1e-2), 1 rough (<= 1e-1), 2 beyond */
static int cls(double e) { return e <= 1e-2 ? 0 : e <= 1e-1 ? 1 : 2; }

int main(int argc, char **argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: %s MODELS_DIR OUTDIR [step]\n", argv[0]);
    return 2;
  }
  const double step = argc > 3 ? atof(argv[3]) : 0.25;
  if (!(step >= 0.05 && step <= 2)) {
    fprintf(stderr, "formulas_map: step: expected a number in [0.05, 2]\n");
    return 2;
  }
  char err[1024];
  const char *files[NMAT] = {NULL, "materials/pdms_8term.ini", "materials/broad_20term.ini"};
  for (int k = 1; k < NMAT; k++) {
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", argv[1], files[k]);
    if (setae_material_load(path, &base_mat[k], err, sizeof err)) {
      fprintf(stderr, "formulas_map: %s\n", err);
      return 1;
    }
  }
  time_t wall0 = time(NULL);
  clock_t c0 = clock();

  /* ---- 1. the maps ---- */
  const double rhos[] = {0.01, 0.1, 0.5};
  /* eps1 from 10^x0 to 10 with x0 = -4 + log10(tau_min/tau_R) rounded down (the fast-unloading
   * regime of a spectrum is set by its fastest term, not by tau_R), but no smaller than the
   * absolute clock resolves; P from 1e-2 to 1e2 */
  int x0[NMAT], nx[NMAT];
  const int ny = (int)lround(4 / step) + 1;
  size_t npts = 0, off[NMAT * 3 + 1];
  for (int k = 0; k < NMAT; k++) {
    setae_material *m = material_at(k, 0.1);
    setae_formulas_params q;
    if (!m || setae_formulas_params_set(m, SETAE_ADHESION_SCHAPERY, KK, RR, D00, 1, 1, 1, &q))
      return 1;
    const size_t nt = setae_material_nterms(m);
    x0[k] = (int)floor(-4 + log10(setae_material_tau(m)[nt - 1] / q.tau_R) + 1e-9);
    /* the solver resolves a retraction time scale >= 1e-12 t_m on the absolute clock
     * (README, "Exit status"): delta00/V = eps1 tau_R >= 2e-12 t_m */
    const int xr = (int)ceil(log10(2e-12 * 40 * tau_max(m) / q.tau_R) - 1e-9);
    if (x0[k] < xr) x0[k] = xr;
    if (x0[k] > -4) x0[k] = -4;
    nx[k] = (int)lround((1 - x0[k]) / step) + 1;
    setae_material_free(&m);
  }
  off[0] = 0;
  for (int k = 0; k < NMAT; k++)
    for (int r = 0; r < 3; r++) {
      npts += (size_t)nx[k] * (size_t)ny;
      off[k * 3 + r + 1] = npts;
    }
  point_t *pts = calloc(npts, sizeof *pts);
  setae_material **mats = calloc(npts, sizeof *mats), *mm[NMAT][3];
  if (!pts || !mats) return 1;
  for (int k = 0; k < NMAT; k++)
    for (int r = 0; r < 3; r++) {
      mm[k][r] = material_at(k, rhos[r]);
      if (!mm[k][r]) {
        fprintf(stderr, "formulas_map: material %s at rho %g\n", mat_name[k], rhos[r]);
        return 1;
      }
    }
  size_t i = 0;
  for (int k = 0; k < NMAT; k++)
    for (int r = 0; r < 3; r++)
      for (int y = 0; y < ny; y++)
        for (int x = 0; x < nx[k]; x++, i++) {
          pts[i].mat = k;
          pts[i].rho = rhos[r];
          pts[i].eps1 = pow(10.0, x0[k] + step * x);
          pts[i].P = pow(10.0, -2 + step * y);
          mats[i] = mm[k][r];
        }
  fprintf(stderr, "formulas_map: %zu map points, 2 threads\n", npts);
  run_all(pts, mats, npts, 1);
  /* the agreement of the criterion with the measured error, per formula and material */
  FILE *fa = open_out(argv[2], "formulas_map_agreement.csv");
  fprintf(fa, "formula,material,rho,points,same_class,criterion_optimistic,criterion_conservative,"
              "worst_optimistic_err,worst_optimistic_pred,max_convergence,checks_failed\n");
  for (int k = 0; k < NMAT; k++)
    for (int r = 0; r < 3; r++) {
      char name[256];
      snprintf(name, sizeof name, "formulas_map_%s_rho%g.csv", mat_name[k], rhos[r]);
      FILE *f = open_out(argv[2], name);
      header(f);
      const point_t *P0 = &pts[off[k * 3 + r]];
      const size_t per = off[k * 3 + r + 1] - off[k * 3 + r];
      for (int y = 0; y < ny; y++) {
        for (int x = 0; x < nx[k]; x++) row(f, &P0[y * nx[k] + x]);
        fprintf(f, "\n");
      }
      fclose(f);
      for (int j = 0; j < NF; j++) {
        size_t n = 0, same = 0, opt = 0, cons = 0, nck = 0;
        double wo_e = 0, wo_p = NAN, mc = 0;
        for (size_t q = 0; q < per; q++) {
          const point_t *p = &P0[q];
          if (!p->ok) continue;
          /* gated rows (85 below, E8 above the threshold) are not judged by their error */
          if ((FID[j] == SETAE_FORMULA_EQ85 && p->P < sqrt(p->rho)) ||
              (FID[j] == SETAE_FORMULA_E8 && p->P >= sqrt(p->rho)))
            continue;
          n++;
          int cm = cls(p->err[j]), cp = cls(p->pred[j]);
          same += cm == cp;
          if (cp < cm) {
            opt++;
            if (p->err[j] > wo_e) {
              wo_e = p->err[j];
              wo_p = p->pred[j];
            }
          }
          cons += cp > cm;
          if (isfinite(p->conv[j])) mc = fmax(mc, p->conv[j]);
          else nck++;
        }
        fprintf(fa, "%s,%s,%g,%zu,%zu,%zu,%zu,%.3e,%.3e,%.2e,%zu\n", fcol[j], mat_name[k], rhos[r],
                n, same, opt, cons, wo_e, wo_p, mc, nck);
      }
    }
  fclose(fa);
  free(pts);
  free(mats);

  /* ---- 2. convergence orders in eps1: rho -> 0, rho -> 1, Prony; each material on the last
   * three decades of its map (10^(x0+2), 10^(x0+1), 10^x0) ---- */
  const double orhos[] = {0.001, 0.01, 0.1, 0.5, 0.9, 0.99}, oP[] = {0.1, 1, 10};
  const double oe[] = {1e-2, 1e-3, 1e-4};
  enum { NOR = 6, NOP = 3, NOE = 3 };
  const size_t no = NMAT * NOR * NOP * NOE;
  point_t *op = calloc(no, sizeof *op);
  setae_material **omats = calloc(no, sizeof *omats), *om[NMAT][NOR];
  if (!op || !omats) return 1;
  for (int k = 0; k < NMAT; k++)
    for (int r = 0; r < NOR; r++) {
      om[k][r] = material_at(k, orhos[r]);
      if (!om[k][r]) return 1;
    }
  i = 0;
  for (int k = 0; k < NMAT; k++)
    for (int r = 0; r < NOR; r++)
      for (int j = 0; j < NOP; j++)
        for (int e = 0; e < NOE; e++, i++) {
          op[i] = (point_t){k, orhos[r], oe[e] * pow(10.0, x0[k] + 4), oP[j], 0, {0}, {0}, {0},
                            {0}, {0}};
          omats[i] = om[k][r];
        }
  fprintf(stderr, "formulas_map: %zu order points\n", no);
  run_all(op, omats, no, 1);
  FILE *fo = open_out(argv[2], "formulas_map_orders.csv");
  fprintf(fo, "material,rho,P,formula,eps1_lo,err_eps1_hi,err_eps1_mid,err_eps1_lo,order_hi_mid,"
              "order_mid_lo,convergence_lo,mu_inc_lo,etaD0_lo\n");
  for (i = 0; i < no; i += NOE) {
    const point_t *p = &op[i];
    for (int j = 0; j < NF; j++) {
      if (FID[j] == SETAE_FORMULA_EQ61 || FID[j] == SETAE_FORMULA_EQ86) continue;
      if ((FID[j] == SETAE_FORMULA_EQ85 && p->P < sqrt(p->rho)) ||
          (FID[j] == SETAE_FORMULA_E8 && p->P >= sqrt(p->rho)))
        continue;
      double e0 = p[0].err[j], e1 = p[1].err[j], e2 = p[2].err[j];
      fprintf(fo, "%s,%g,%g,%s,%.0e,%.4e,%.4e,%.4e,%.3f,%.3f,%.2e,%.3e,%.3e\n", mat_name[p->mat],
              p->rho, p->P, fcol[j], p[2].eps1, e0, e1, e2, log10(e0 / e1), log10(e1 / e2),
              p[2].conv[j], p[2].par.mu_inc, p[2].par.etaD0);
    }
  }
  fclose(fo);
  free(op);
  free(omats);
  for (int k = 0; k < NMAT; k++) {
    for (int r = 0; r < 3; r++) setae_material_free(&mm[k][r]);
    for (int r = 0; r < NOR; r++) setae_material_free(&om[k][r]);
    setae_material_free(&base_mat[k]);
  }
  fprintf(stderr, "formulas_map: done in %.0f s wall, %.1f s CPU\n", difftime(time(NULL), wall0),
          (double)(clock() - c0) / CLOCKS_PER_SEC);
  return 0;
}
