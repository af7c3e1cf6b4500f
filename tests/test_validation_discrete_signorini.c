/* The discrete engine's contact switching on both linear-algebra paths, and its criteria across
 * their scales (issue 18, items 11 and 3).
 *  1. A hexagonal s = 2.5 b array on a half-space under R = 500 b (1069 pillars, 367 in contact at
 *     delta0 = 1), law none, a monotone displacement ramp: after every event (the engine's state
 *     hook) no attached pillar is in tension and no free pillar is inside the punch, to the
 *     state's switch tolerances; no pillar ever detaches, and the FFT path gives the dense path's
 *     touches and Q_m (1e-9). Elastic (Phi = 1): Q_m against an independent solve of the
 *     Signorini problem at delta0 = 1 (principal pivoting with a Cholesky written here, on the
 *     compliance built here from its closed form c0 + 1/(pi d)), 1e-9. Standard solid: rtol
 *     1e-4 .. 1e-8 (before the fix the FFT path detached 2-16 pillars and Q_m moved by 4e-5).
 *  2. The same array under a force ramp to Q = 40 and creep: the FFT path at rtol 1e-10 (before:
 *     IDA_ERR_FAIL), no detachment, the hook clean, delta0 at the end against the dense path.
 *  3. Five pillars, Schapery, pc and SLP with the critical value from 1e-10 to 1e3: the steps stay
 *     bounded (before: 2e5 steps and IDA_TOO_MUCH_WORK for Schapery at P_c = 1e-10). As
 *     P_c -> 0 the last pillar leaves as soon as rho P^2 = P_c^2 (its memory integral has no time
 *     to grow), so Q_off -> -P_c/sqrt(rho) (Schapery) and -P_c (pc); and the problem with
 *     E_inf = 1e10, P_c = 1 is the one with E_inf = 1, P_c = 1e-10 in other force units. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "discrete/engine_impl.h"
#include "setae/discrete.h"
#include "setae/error.h"
#include "setae/lattice.h"
#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/scene.h"
#include "adhesion_kit.h"

static const double NU = 0.5, B = 1.0, L = 4.0, PI = 3.14159265358979323846;

typedef struct {
  long states, bad_tension, bad_inside;
  double worst_P, worst_w; /* the largest violations seen, in units of the tolerances */
} sig_check;

static void signorini_hook(void *ud, const dstate_view *s) {
  sig_check *c = ud;
  c->states++;
  for (size_t j = 0; j < s->n; j++) {
    double f = s->pb->f[j];
    if (s->att[j]) {
      if (s->pb->law == SETAE_ADHESION_NONE && s->P[j] < -s->tol_P) {
        c->bad_tension++;
        if (-s->P[j] / s->tol_P > c->worst_P) c->worst_P = -s->P[j] / s->tol_P;
      }
    } else if (isfinite(f)) {
      double pen = s->delta - f - s->w[j];
      if (pen > s->tol_w) {
        c->bad_inside++;
        if (pen / s->tol_w > c->worst_w) c->worst_w = pen / s->tol_w;
      }
    }
  }
}

static setae_scene *scene(int elastic, double E, double spacing, setae_lattice lat, double R,
                          double radius, setae_protocol *p, setae_adhesion_law law, double crit) {
  setae_scene *sc = NULL;
  setae_material *m = NULL;
  int st = setae_scene_create(&sc);
  if (!st)
    st = elastic ? setae_material_create_prony(0, NULL, NULL, &m)
                 : setae_material_create_standard_solid(0.5, 1.0, &m);
  if (!st) st = setae_scene_set_material(sc, m);
  setae_discrete_array da = {{E, NU, B, L, spacing, lat, NAN}, {SETAE_BACKING_HALFSPACE, NAN, NU},
                             radius};
  if (!st) st = setae_scene_set_discrete(sc, &da);
  if (!st) st = setae_scene_set_sphere(sc, R);
  if (!st) st = setae_scene_set_protocol(sc, p);
  if (!st) st = tk_set_adhesion(sc, law, crit);
  if (!st) st = setae_scene_set_output(sc, 2, NAN);
  setae_material_free(&m);
  setae_protocol_free(&p);
  if (st) {
    fprintf(stderr, "scene set-up failed: %s\n", setae_strerror(st));
    setae_scene_free(&sc);
  }
  return sc;
}

/* the integrator of run(): IDA, or the reduced engine (the default under displacement control)
 * for the ramps */
static setae_discrete_method g_method = SETAE_DISCRETE_IDA;

static setae_discrete *run(setae_scene *sc, setae_discrete_linalg lin, double rtol, sig_check *c) {
  setae_discrete *d = NULL;
  char msg[400];
  if (!sc) return NULL;
  int cs = setae_discrete_create(sc, &d, msg, sizeof msg); /* the engine keeps its own copy */
  setae_scene_free(&sc);
  if (cs != SETAE_OK) {
    fprintf(stderr, "create: %s\n", msg);
    return NULL;
  }
  setae_discrete_set_method(d, g_method);
  setae_discrete_set_linalg(d, lin);
  setae_discrete_set_rtol(d, rtol);
  if (c) {
    memset(c, 0, sizeof *c);
#ifndef SETAE_TEST_NO_HOOK /* (to run this file against the engine before the hook existed) */
    d->state_hook = signorini_hook;
    d->state_hook_data = c;
#else
    c->states = 1;
#endif
  }
  if (setae_discrete_run(d) != SETAE_OK) {
    fprintf(stderr, "run (%s, rtol %g): %s\n", lin == SETAE_DISCRETE_LINALG_FFT ? "fft" : "dense",
            rtol, setae_discrete_message(d));
    setae_discrete_free(&d);
  }
  return d;
}

static int hook_clean(const char *what, const sig_check *c) {
  int ok = c->states > 0 && c->bad_tension == 0 && c->bad_inside == 0;
  if (!ok)
    fprintf(stderr,
            "%s: %ld states, %ld attached in tension (worst %.3g tol), %ld free inside the punch "
            "(worst %.3g tol)\n",
            what, c->states, c->bad_tension, c->worst_P, c->bad_inside, c->worst_w);
  return ok;
}

/* In-place Cholesky of the leading n x n of A (row-major, ld n); 0 on success. */
static int chol(double *A, size_t n) {
  for (size_t i = 0; i < n; i++) {
    for (size_t j = 0; j <= i; j++) {
      double s = A[i * n + j];
      for (size_t k = 0; k < j; k++) s -= A[i * n + k] * A[j * n + k];
      if (i == j) {
        if (!(s > 0)) return 1;
        A[i * n + i] = sqrt(s);
      } else
        A[i * n + j] = s / A[j * n + j];
    }
  }
  return 0;
}

/* The elastic Signorini problem C P / E = delta - f on the contact set, P >= 0, gap >= 0, by
 * principal pivoting (exchange every infeasible pillar; one at a time after three rounds without
 * progress). C_jk = c0 (j = k), 1/(pi d_jk) otherwise. Returns the total force, NaN on failure. */
static double lcp_total(const setae_lattice_sites *Ls, double E, double c0, double R,
                        double delta) {
  size_t n = setae_lattice_n(Ls);
  const double *x = setae_lattice_x(Ls), *y = setae_lattice_y(Ls);
  unsigned char *in = calloc(n, 1);
  size_t *idx = malloc(n * sizeof *idx);
  double *P = calloc(n, sizeof *P), *A = malloc(n * n * sizeof *A), *rhs = malloc(n * sizeof *rhs);
  double Q = NAN;
  if (!in || !idx || !P || !A || !rhs) goto out;
#define CJK(j, k)                                                                              \
  ((j) == (k) ? c0 : 1.0 / (PI * hypot(x[j] - x[k], y[j] - y[k])))
  for (size_t j = 0; j < n; j++) in[j] = (x[j] * x[j] + y[j] * y[j]) / (2 * R) < delta;
  size_t best = (size_t)-1, fails = 0;
  for (int it = 0; it < 10000; it++) {
    size_t ns = 0;
    for (size_t j = 0; j < n; j++)
      if (in[j]) idx[ns++] = j;
    for (size_t a = 0; a < ns; a++) {
      for (size_t b = 0; b < ns; b++) A[a * ns + b] = CJK(idx[a], idx[b]);
      size_t j = idx[a];
      rhs[a] = E * (delta - (x[j] * x[j] + y[j] * y[j]) / (2 * R));
    }
    if (chol(A, ns)) goto out;
    for (size_t a = 0; a < ns; a++) { /* forward */
      double s = rhs[a];
      for (size_t k = 0; k < a; k++) s -= A[a * ns + k] * rhs[k];
      rhs[a] = s / A[a * ns + a];
    }
    for (size_t a = ns; a-- > 0;) { /* back */
      double s = rhs[a];
      for (size_t k = a + 1; k < ns; k++) s -= A[k * ns + a] * rhs[k];
      rhs[a] = s / A[a * ns + a];
    }
    memset(P, 0, n * sizeof *P);
    for (size_t a = 0; a < ns; a++) P[idx[a]] = rhs[a];
    size_t viol = 0, last = 0;
    for (size_t j = 0; j < n; j++) {
      int v;
      if (in[j])
        v = P[j] < -1e-13 * E;
      else {
        double w = 0;
        for (size_t a = 0; a < ns; a++) w += CJK(j, idx[a]) * P[idx[a]];
        v = delta - (x[j] * x[j] + y[j] * y[j]) / (2 * R) - w / E > 1e-13;
      }
      if (v) {
        viol++;
        last = j;
        idx[n - viol] = j; /* the tail of idx is free now */
      }
    }
    if (!viol) {
      Q = 0;
      for (size_t j = 0; j < n; j++) Q += P[j];
      break;
    }
    if (viol < best) {
      best = viol;
      fails = 0;
    } else
      fails++;
    if (fails >= 3)
      in[last] = !in[last];
    else
      for (size_t v = 0; v < viol; v++) in[idx[n - 1 - v]] = !in[idx[n - 1 - v]];
  }
#undef CJK
out:
  free(in);
  free(idx);
  free(P);
  free(A);
  free(rhs);
  return Q;
}

static setae_protocol *ramp(void) {
  setae_protocol *p = NULL;
  double t[2] = {0, 1}, v[2] = {0, 1};
  setae_protocol_create_table(SETAE_CONTROL_DISPLACEMENT, 2, t, v, &p);
  return p;
}

static int check_ramp(void) {
  int ok = 1;
  /* elastic: both paths and the independent solve */
  setae_discrete *dd = run(scene(1, 1, 2.5, SETAE_LATTICE_HEXAGONAL, 500, NAN, ramp(),
                                 SETAE_ADHESION_NONE, 0),
                           SETAE_DISCRETE_LINALG_DENSE, 1e-6, NULL);
  sig_check cf;
  setae_discrete *df = run(scene(1, 1, 2.5, SETAE_LATTICE_HEXAGONAL, 500, NAN, ramp(),
                                 SETAE_ADHESION_NONE, 0),
                           SETAE_DISCRETE_LINALG_FFT, 1e-6, &cf);
  if (!dd || !df) return 0;
  const setae_discrete_summary *Sd = setae_discrete_get_summary(dd),
                               *Sf = setae_discrete_get_summary(df);
  CHECK(Sd->n_pillars > 500 && Sf->linalg == SETAE_DISCRETE_LINALG_FFT);
  setae_fibril_array fa = {1, NU, B, L, 2.5, SETAE_LATTICE_HEXAGONAL, NAN};
  double c0 = NAN;
  CHECK(setae_compliance_c0(&fa, &c0) == SETAE_OK);
  /* c0 = 1/lambda_f + 1/lambda_s, lambda_f = pi b^2 (1 - nu^2)/l, lambda_s = 2b (README) */
  CHECK_CLOSE(c0, 1 / (PI * B * B * (1 - NU * NU) / L) + 1 / (2 * B), 1e-14);
  double Qlcp = lcp_total(setae_discrete_sites(dd), 1.0, c0, 500, 1.0);
  printf("elastic: Q_m dense %.15g fft %.15g lcp %.15g; detach %zu / %zu; hook %ld states\n",
         Sd->Q_m, Sf->Q_m, Qlcp, Sd->detach_events, Sf->detach_events, cf.states);
  CHECK(fabs(Sd->Q_m - Qlcp) <= 1e-9 * Qlcp);
  CHECK(fabs(Sf->Q_m - Qlcp) <= 1e-9 * Qlcp);
  CHECK(Sd->detach_events == 0 && Sf->detach_events == 0);
  CHECK(Sf->touch_events == Sd->touch_events && Sf->n_contact_max == Sd->n_contact_max);
  ok &= hook_clean("elastic fft", &cf);
  setae_discrete_free(&dd);
  setae_discrete_free(&df);
  /* standard solid, over rtol */
  const double rt[] = {1e-4, 1e-6, 1e-8};
  for (size_t k = 0; k < sizeof rt / sizeof rt[0]; k++) {
    sig_check c1, c2;
    dd = run(scene(0, 1, 2.5, SETAE_LATTICE_HEXAGONAL, 500, NAN, ramp(), SETAE_ADHESION_NONE, 0),
             SETAE_DISCRETE_LINALG_DENSE, rt[k], &c1);
    df = run(scene(0, 1, 2.5, SETAE_LATTICE_HEXAGONAL, 500, NAN, ramp(), SETAE_ADHESION_NONE, 0),
             SETAE_DISCRETE_LINALG_FFT, rt[k], &c2);
    if (!dd || !df) return 0;
    Sd = setae_discrete_get_summary(dd);
    Sf = setae_discrete_get_summary(df);
    printf("rtol %g: Q_m dense %.15g fft %.15g (rel %.2e); touch %zu / %zu, detach %zu / %zu\n",
           rt[k], Sd->Q_m, Sf->Q_m, fabs(Sf->Q_m / Sd->Q_m - 1), Sd->touch_events,
           Sf->touch_events, Sd->detach_events, Sf->detach_events);
    CHECK(fabs(Sf->Q_m - Sd->Q_m) <= 1e-9 * Sd->Q_m);
    CHECK(Sd->detach_events == 0 && Sf->detach_events == 0);
    CHECK(Sf->touch_events == Sd->touch_events);
    ok &= hook_clean("standard solid dense", &c1);
    ok &= hook_clean("standard solid fft", &c2);
    setae_discrete_free(&dd);
    setae_discrete_free(&df);
  }
  return ok;
}

static int check_creep(void) {
  int ok = 1;
  double t[3] = {0, 1, 10}, v[3] = {0, 40, 40};
  setae_protocol *p1 = NULL, *p2 = NULL;
  setae_protocol_create_table(SETAE_CONTROL_FORCE, 3, t, v, &p1);
  setae_protocol_create_table(SETAE_CONTROL_FORCE, 3, t, v, &p2);
  sig_check c1, c2;
  setae_discrete *df =
      run(scene(0, 1, 2.5, SETAE_LATTICE_HEXAGONAL, 500, NAN, p1, SETAE_ADHESION_NONE, 0),
          SETAE_DISCRETE_LINALG_FFT, 1e-10, &c1);
  setae_discrete *dd =
      run(scene(0, 1, 2.5, SETAE_LATTICE_HEXAGONAL, 500, NAN, p2, SETAE_ADHESION_NONE, 0),
          SETAE_DISCRETE_LINALG_DENSE, 1e-10, &c2);
  if (!df || !dd) return 0;
  const setae_discrete_summary *Sf = setae_discrete_get_summary(df),
                               *Sd = setae_discrete_get_summary(dd);
  const setae_discrete_row *rf = setae_discrete_rows(df), *rd = setae_discrete_rows(dd);
  double ef = rf[setae_discrete_nrows(df) - 1].delta, ed = rd[setae_discrete_nrows(dd) - 1].delta;
  printf("creep: %zu pillars, delta(10) fft %.15g dense %.15g; detach %zu / %zu, touch %zu / %zu\n",
         Sf->n_pillars, ef, ed, Sf->detach_events, Sd->detach_events, Sf->touch_events,
         Sd->touch_events);
  CHECK(Sf->n_pillars > 500);
  CHECK(Sf->detach_events == 0 && Sd->detach_events == 0);
  CHECK(Sf->touch_events == Sd->touch_events);
  CHECK(fabs(ef - ed) <= 1e-9 * ed);
  ok &= hook_clean("creep fft", &c1);
  ok &= hook_clean("creep dense", &c2);
  setae_discrete_free(&df);
  setae_discrete_free(&dd);
  return ok;
}

/* Step-hold-retract on five pillars (patch radius 4.5, square spacing 4, R = 200). */
static const setae_discrete_summary *five(setae_adhesion_law law, double E, double crit,
                                          setae_discrete **d) {
  setae_protocol *p = NULL;
  setae_protocol_create_step_hold_retract(SETAE_CONTROL_DISPLACEMENT, 1, 10, 0.1, &p);
  *d = run(scene(0, E, 4, SETAE_LATTICE_SQUARE, 200, 4.5, p, law, crit),
           SETAE_DISCRETE_LINALG_DENSE, 1e-8, NULL);
  return *d ? setae_discrete_get_summary(*d) : NULL;
}

static int check_scales(void) {
  const double pc[] = {1e-10, 1e-6, 1e-3, 0.5, 1e3};
  const setae_adhesion_law laws[] = {SETAE_ADHESION_SCHAPERY, SETAE_ADHESION_PC,
                                     SETAE_ADHESION_SLP};
  const char *names[] = {"schapery", "pc", "slp"};
  for (size_t l = 0; l < 3; l++)
    for (size_t k = 0; k < sizeof pc / sizeof pc[0]; k++) {
      if (laws[l] == SETAE_ADHESION_SLP && pc[k] > 1) continue; /* see validation/README */
      setae_discrete *d = NULL;
      const setae_discrete_summary *S = five(laws[l], 1, pc[k], &d);
      if (!S) return 0;
      printf("%s %g: %zu pillars, steps %ld, Q_off %.10g (Q_off/crit %.8g), t_end %.10g\n",
             names[l], pc[k], S->n_pillars, S->steps, S->Q_pulloff, S->Q_pulloff / pc[k],
             S->t_end);
      CHECK(S->n_pillars == 5 && S->detached);
      CHECK(S->steps <= 1500);
      if (pc[k] == 1e-10 && laws[l] == SETAE_ADHESION_SCHAPERY)
        CHECK(fabs(S->Q_pulloff / pc[k] + 1 / sqrt(0.5)) <= 2e-4 / sqrt(0.5));
      if (pc[k] == 1e-10 && laws[l] == SETAE_ADHESION_PC)
        CHECK(fabs(S->Q_pulloff / pc[k] + 1) <= 1e-4);
      setae_discrete_free(&d);
    }
  /* the same problem in other force units: E = 1e10, P_c = 1 against E = 1, P_c = 1e-10 */
  setae_discrete *d1 = NULL, *d2 = NULL;
  const setae_discrete_summary *S1 = five(SETAE_ADHESION_SCHAPERY, 1, 1e-10, &d1),
                               *S2 = five(SETAE_ADHESION_SCHAPERY, 1e10, 1, &d2);
  if (!S1 || !S2) return 0;
  printf("rescaled: Q_off %.15g x 1e10 = %.15g against %.15g; t_end %.15g / %.15g\n",
         S1->Q_pulloff, S1->Q_pulloff * 1e10, S2->Q_pulloff, S1->t_end, S2->t_end);
  /* equal to the accuracy at P_c = 1e-10 P_s (the tolerance floor: 3e-5, validation/README),
   * not to round-off: the rounding of the two problems differs */
  CHECK(fabs(S1->Q_pulloff * 1e10 - S2->Q_pulloff) <= 1e-4 * fabs(S2->Q_pulloff));
  CHECK(fabs(S1->t_end - S2->t_end) <= 1e-9 * S2->t_end);
  setae_discrete_free(&d1);
  setae_discrete_free(&d2);
  return 1;
}

int main(void) {
  int ok = 1;
  ok &= check_scales();
  ok &= check_ramp();
  ok &= check_creep();
  /* the ramps again on the reduced engine (AUTO's choice under displacement control) */
  g_method = SETAE_DISCRETE_REDUCED;
  printf("reduced engine:\n");
  ok &= check_ramp();
  CHECK(ok);
  CHECK_DONE();
}
