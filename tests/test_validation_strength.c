/* Strength statistics (issue 20, [adhesion] strength): independent pillars (backing none) under a
 * flat punch larger than the sample, law pc, Weibull strengths P_c,j = P_c s_j, P(s <= x) =
 * 1 - exp(-x^m). Every attached pillar has the same force history P(t) (all touch at 0+, no
 * coupling), so pillar j leaves when P(t) < -P_c,j: the array is the fibre bundle with equal load
 * sharing and thresholds P_c,j.
 *  1. displacement control: Q_pulloff = -max_k (N - k + 1) P_c,(k) over the sorted strengths
 *     (exactly, every run); as N grows Q_pulloff/N -> -(m e)^(-1/m) P_c (the maximum of
 *     x e^(-x^m) at x = m^(-1/m)), with Smith's (1982) mean correction 0.996 b N^(-2/3), b =
 *     [x*^4 f^2 / (2 f + x* f')]^(1/3) at x*, and Daniels' (1945) spread x* sqrt(F (1 - F) / N),
 *     F = 1 - e^(-1/m): the mean of 20 seeds at N = 1024, the spread at N = 64 and 1024 (ratio 4);
 *  2. force control: the bursts are the gaps between the records of F_k = (N - k + 1) P_c,(k)
 *     (exactly, every run, the final collapse excepted), and their distribution is Hemmer and
 *     Hansen's, D(D)/N = D^(D-1)/(D! m) int_0^1 (1 - u) u^(D-1) e^(-D u - u/m) du for Weibull
 *     (u = x p(x)/(1 - P(x)) = m x^m), tail D^(-5/2);
 *  3. reproducibility: the strengths of a patch are bit-identical when built on two threads at
 *     once, independent of the patch (a pillar keeps its strength in a larger patch), and the
 *     samples' moments are those of the law (lognormal, normal: mean 1, cv; Weibull:
 *     Gamma(1 + 1/m)); neighbours are uncorrelated. */
#include <gsl/gsl_integration.h>
#include <gsl/gsl_sf_gamma.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "io/scene_load.h"
#include "scene/scene_impl.h"
#include "setae/discrete.h"
#include "setae/error.h"
#include "setae/scene.h"
#include "testkit.h"

static const double PC = 0.3, M = 5;

/* A sample of nx x ny pillars on backing none under a flat plate; law pc, the given strength
 * lines; displacement step-hold-retract, or (force) a force table into tension. */
static setae_scene *scene_of(long nx, long ny, const char *strength, int force) {
  char text[2048];
  double qmax = 0.8 * PC * (double)(nx * ny); /* beyond the bundle's strength (m e)^(-1/5) = 0.59 */
  char proto[256];
  if (force)
    snprintf(proto, sizeof proto,
             "type = table\ncontrol = force\npoints = 0:0, 1:%.17g, 11:%.17g\n", 0.1 * qmax,
             -qmax);
  else
    snprintf(proto, sizeof proto,
             "type = step-hold-retract\ncontrol = displacement\ndelta_max = 0.5\nt_hold = 1\n"
             "V = 0.5\n");
  snprintf(text, sizeof text,
           "[material]\nmodel = standard-solid\nrho = 0.999999\ntau = 1\n"
           "[foundation]\ntype = discrete\nE_inf = 1\nnu = 0.5\nb = 1\nl = 4\nspacing = 4\n"
           "lattice = square\nbacking = none\npatch = rectangle\nnx = %ld\nny = %ld\n"
           "[punch]\nshape = flat\nradius_p = %g\n[protocol]\n%s"
           "[adhesion]\nlaw = pc\nP_c = %.17g\n%s\n[output]\nn = 2\n",
           nx, ny, 4.0 * (double)(nx + ny), proto, PC, strength);
  setae_scene *sc = NULL;
  char err[512] = "";
  if (setae_scene_load_mem("strength.ini", text, strlen(text), &sc, err, sizeof err) != SETAE_OK) {
    fprintf(stderr, "scene: %s\n", err);
    exit(2);
  }
  return sc;
}

/* Runs sc (t_stop < 0: the whole protocol) with pillar rows at t = 0: the strengths into *crit
 * (malloc'd, N entries). */
static setae_discrete *run(const setae_scene *sc, double t_stop, double **crit, size_t *n) {
  setae_scene *c = setae_scene_clone(sc);
  if (t_stop > 0) setae_scene_set_output(c, 2, t_stop);
  setae_discrete *d = NULL;
  char msg[400] = "";
  int st = setae_discrete_create(c, &d, msg, sizeof msg);
  double t0 = 0;
  if (!st) {
    setae_discrete_set_linalg(d, SETAE_DISCRETE_LINALG_FFT); /* diagonal C: PCG converges at once */
    setae_discrete_set_pillar_times(d, 1, &t0);
    st = setae_discrete_run(d);
    if (st) snprintf(msg, sizeof msg, "%s", setae_discrete_message(d));
  }
  setae_scene_free(&c);
  if (st) {
    fprintf(stderr, "run: %s (%s)\n", setae_strerror(st), msg);
    exit(2);
  }
  *n = setae_discrete_npillar_rows(d);
  *crit = xmalloc(*n * sizeof **crit);
  const setae_pillar_row *p = setae_discrete_pillar_rows(d);
  for (size_t j = 0; j < *n; j++) (*crit)[j] = p[j].strength;
  return d;
}

static int cmpd(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

/* max_k (N - k + 1) c_(k) of the sorted c (sorted in place) */
static double bundle_strength(double *c, size_t n) {
  qsort(c, n, sizeof *c, cmpd);
  double b = 0;
  for (size_t k = 0; k < n; k++) b = fmax(b, c[k] * (double)(n - k));
  return b;
}

static void mean_sd(const double *v, size_t n, double *mean, double *sd) {
  double s = 0, s2 = 0;
  for (size_t k = 0; k < n; k++) s += v[k];
  *mean = s / (double)n;
  for (size_t k = 0; k < n; k++) s2 += (v[k] - *mean) * (v[k] - *mean);
  *sd = sqrt(s2 / (double)(n - 1));
}

/* Under AddressSanitizer (about 16x slower) the statistics run on fewer seeds and are printed, not
 * checked; every per-run identity is still checked on each run. */
#if defined(__SANITIZE_ADDRESS__)
#define STRENGTH_QUICK 1
#else
#define STRENGTH_QUICK 0
#endif

static void check_displacement(void) {
  const double xs = pow(M, -1 / M), F = 1 - exp(-1 / M), mu = pow(M * M_E, -1 / M);
  /* Smith's correction: f = m x^(m-1) e^(-x^m), f' = f ((m-1)/x - m x^(m-1)) at x* */
  double f = M * pow(xs, M - 1) * exp(-1 / M), fp = f * ((M - 1) / xs - M * pow(xs, M - 1));
  double bS = cbrt(pow(xs, 4) * f * f / (2 * f + xs * fp));
  const long side[2] = {8, 32};
  const size_t seeds[2] = {STRENGTH_QUICK ? 8 : 80, STRENGTH_QUICK ? 3 : 20};
  double sd[2], mean[2];
  for (int a = 0; a < 2; a++) {
    size_t ns = seeds[a], N = (size_t)(side[a] * side[a]);
    double *q = xmalloc(ns * sizeof *q), worst = 0;
    for (size_t s = 0; s < ns; s++) {
      char str[128];
      snprintf(str, sizeof str, "strength = weibull\nm = %g\nseed = %zu", M, 1000 + s);
      setae_scene *sc = scene_of(side[a], side[a], str, 0);
      double *c;
      size_t n;
      setae_discrete *d = run(sc, -1, &c, &n);
      CHECK(n == N);
      double Fb = bundle_strength(c, n), Qp = setae_discrete_get_summary(d)->Q_pulloff;
      worst = fmax(worst, fabs(Qp + Fb) / Fb);
      q[s] = -Qp / ((double)N * PC);
      CHECK(setae_discrete_get_summary(d)->largest_avalanche == 1); /* one pillar at a time */
      free(c);
      setae_discrete_free(&d);
      setae_scene_free(&sc);
    }
    CHECK(worst < 1e-6); /* Q_pulloff is the bundle's strength of its own pillars */
    mean_sd(q, ns, &mean[a], &sd[a]);
    double dan = xs * sqrt(F * (1 - F) / (double)N), smith = mu + 0.996 * bS * pow((double)N, -2.0 / 3);
    printf("N = %4zu, %zu seeds: Q_pulloff/(N P_c) mean %.5f (limit %.5f, Smith %.5f), sd %.5f "
           "(Daniels %.5f); |Q_pulloff + bundle strength| <= %.1e relative\n",
           N, ns, mean[a], mu, smith, sd[a], dan, worst);
    /* the mean within 3 standard errors of Smith's (one run of Daniels' sd each) */
    CHECK(STRENGTH_QUICK || fabs(mean[a] - smith) <= 3 * dan / sqrt((double)ns));
    /* the sd within 3 of its standard errors, 1/sqrt(2 (ns - 1)) relative */
    CHECK(STRENGTH_QUICK || fabs(sd[a] / dan - 1) <= 3 / sqrt(2.0 * (double)(ns - 1)) + 0.05);
    free(q);
  }
  /* N^(-1/2): 16 x the pillars, a quarter of the spread (3 standard errors of the ratio) */
  double ratio = sd[0] / sd[1], tol = 3 * sqrt(1 / (2.0 * 79) + 1 / (2.0 * 19));
  printf("spread ratio N = 64 / N = 1024: %.3f (N^(-1/2): 4, 3-sigma band x/ e^%.2f)\n", ratio,
         tol);
  CHECK(STRENGTH_QUICK || fabs(log(ratio / 4)) <= tol);
}

/* ---- force control: bursts ---------------------------------------------------------------- */

typedef struct {
  double m;
  int D;
} hh_par;
static double hh_integrand(double u, void *p) {
  const hh_par *q = p;
  return (1 - u) * pow(u, q->D - 1) * exp(-q->D * u - u / q->m);
}
/* Hemmer and Hansen's D(D)/N for Weibull thresholds of modulus m (GSL's QAGS). */
static double hh(double m, int D) {
  gsl_integration_workspace *w = gsl_integration_workspace_alloc(200);
  hh_par q = {m, D};
  gsl_function fn = {hh_integrand, &q};
  double r = 0, e = 0;
  gsl_integration_qags(&fn, 0, 1, 0, 1e-10, 200, w, &r, &e);
  gsl_integration_workspace_free(w);
  return exp((D - 1) * log(D) - gsl_sf_lngamma(D + 1)) / m * r;
}

static void check_force(void) {
  const long side = 32;
  const size_t N = (size_t)(side * side), nseeds = STRENGTH_QUICK ? 2 : 6;
  double cnt[4] = {0, 0, 0, 0}; /* bursts of 1, 2, 3 pillars */
  size_t mism = 0, bursts = 0;
  for (size_t s = 0; s < nseeds; s++) {
    char str[128];
    snprintf(str, sizeof str, "strength = weibull\nm = %g\nseed = %zu", M, 77 + s);
    setae_scene *sc = scene_of(side, side, str, 1);
    double *c;
    size_t n;
    setae_discrete *d = run(sc, -1, &c, &n);
    /* the engine's bursts: the attached count's drops at event rows, before the collapse */
    const setae_discrete_row *r = setae_discrete_rows(d);
    size_t nr = setae_discrete_nrows(d), *eb = xmalloc(N * sizeof *eb), ne = 0;
    for (size_t k = 1; k < nr; k++)
      if (r[k].n_attached < r[k - 1].n_attached && r[k].n_attached > 0)
        eb[ne++] = r[k - 1].n_attached - r[k].n_attached;
    CHECK(setae_discrete_get_summary(d)->force_jump == 1);
    /* the records of F_k = (N - k) c_(k) (0-based k) and their gaps */
    qsort(c, n, sizeof *c, cmpd);
    size_t *xb = xmalloc(N * sizeof *xb), nx = 0, at = 0;
    double rec = -1;
    for (size_t k = 0; k < n; k++) {
      double Fk = c[k] * (double)(n - k);
      if (Fk > rec) {
        if (k) xb[nx++] = k - at;
        rec = Fk;
        at = k;
      }
    }
    CHECK(ne == nx);
    for (size_t k = 0; k < ne && k < nx; k++) mism += eb[k] != xb[k];
    for (size_t k = 0; k < ne; k++)
      if (eb[k] <= 3) cnt[eb[k]]++;
    bursts += ne;
    free(eb);
    free(xb);
    free(c);
    setae_discrete_free(&d);
    setae_scene_free(&sc);
  }
  CHECK(mism == 0);
  printf("force control, N = %zu x %zu seeds: %zu bursts, %zu differ from the record gaps\n", N,
         nseeds, bursts, mism);
  for (int D = 1; D <= 3; D++) {
    double want = hh(M, D) * (double)(N * nseeds);
    printf("  bursts of %d: %g (Hemmer-Hansen %.1f)\n", D, cnt[D], want);
    CHECK(fabs(cnt[D] - want) <= 4 * sqrt(want) + 0.05 * want);
  }
}

/* ---- reproducibility ------------------------------------------------------------------------ */

typedef struct {
  const setae_scene *sc;
  double *crit;
  size_t n;
} job;
static void *job_run(void *p) {
  job *j = p;
  setae_discrete *d = run(j->sc, 1e-3, &j->crit, &j->n);
  setae_discrete_free(&d);
  return NULL;
}

static void check_moments(const char *strength, double want_mean, double want_cv) {
  setae_scene *sc = scene_of(100, 100, strength, 0);
  double *c;
  size_t n;
  setae_discrete *d = run(sc, 1e-3, &c, &n);
  double mean, sd, cov = 0;
  for (size_t k = 0; k < n; k++) c[k] /= PC;
  mean_sd(c, n, &mean, &sd);
  for (size_t k = 1; k < n; k++) cov += (c[k] - mean) * (c[k - 1] - mean);
  double corr = cov / (double)(n - 1) / (sd * sd), se = want_cv * want_mean / sqrt((double)n);
  char label[128];
  snprintf(label, sizeof label, "%s", strength);
  for (char *p = label; *p; p++)
    if (*p == '\n') *p = ' ';
  printf("%s: N = %zu, mean %.4f (%.4f), cv %.4f (%.4f), lag-1 correlation %.4f\n", label, n,
         mean, want_mean, sd / mean, want_cv, corr);
  CHECK(fabs(mean - want_mean) <= 4 * se);
  CHECK(fabs(sd / mean - want_cv) <= 0.05 * want_cv);
  CHECK(fabs(corr) <= 4 / sqrt((double)n));
  free(c);
  setae_discrete_free(&d);
  setae_scene_free(&sc);
}

static void check_reproducible(void) {
  setae_scene *sc = scene_of(60, 50, "strength = weibull\nm = 3\nseed = 12345", 0);
  job a = {sc, NULL, 0}, b = {sc, NULL, 0}, c1 = {sc, NULL, 0};
  job_run(&c1); /* one thread */
  pthread_t ta, tb;
  CHECK(pthread_create(&ta, NULL, job_run, &a) == 0);
  CHECK(pthread_create(&tb, NULL, job_run, &b) == 0);
  pthread_join(ta, NULL);
  pthread_join(tb, NULL);
  CHECK(a.n == c1.n && b.n == c1.n);
  CHECK(memcmp(a.crit, c1.crit, c1.n * sizeof *c1.crit) == 0);
  CHECK(memcmp(b.crit, c1.crit, c1.n * sizeof *c1.crit) == 0);
  /* another seed: every strength differs */
  setae_scene *sd = scene_of(60, 50, "strength = weibull\nm = 3\nseed = 12346", 0);
  job e = {sd, NULL, 0};
  job_run(&e);
  size_t same = 0;
  for (size_t k = 0; k < e.n; k++) same += e.crit[k] == c1.crit[k];
  CHECK(same == 0);
  printf("reproducible: %zu strengths bit-identical on 1 and 2 threads; another seed shares %zu\n",
         c1.n, same);
  free(a.crit);
  free(b.crit);
  free(c1.crit);
  free(e.crit);
  setae_scene_free(&sc);
  setae_scene_free(&sd);
}

int main(void) {
  check_reproducible();
  check_moments("strength = weibull\nm = 5\nseed = 3", tgamma(1 + 1 / M),
                sqrt(tgamma(1 + 2 / M) / pow(tgamma(1 + 1 / M), 2) - 1));
  check_moments("strength = lognormal\ncv = 0.3\nseed = 4", 1, 0.3);
  check_moments("strength = normal\ncv = 0.2\nseed = 5", 1, 0.2);
  check_displacement();
  check_force();
  CHECK_DONE();
}
