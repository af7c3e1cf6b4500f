/* asymptotics.c: Section 5 of Argatov & Papangelo (eqs. 61-90) against converged numerics.
 *
 * Scene: Winkler-type foundation (k_inf), standard solid (rho, tau_R), paraboloid R, step delta00
 * held to t_m and retracted at speed V (eq. 54), Schapery's criterion with the critical pressure
 * p_c (eq. 63); pbar_c = p_c/k_inf [length]. Numerics: the IDA solver at rtol 1e-11 ("converged"),
 * its self-convergence against rtol 1e-9, eq. 61 by quadrature, and a few spot checks against
 * the independent CVODE reference (setae/reference.h).
 *
 * The formulas, written with pbar_c (b Gc/(chi E_inf) = (p_c/E_inf)^2, chi an area), a_m^2 = 2 R
 * delta00, Q_s = pi k_inf R delta00^2:
 *   eq. 61   int_0^D Phi(D - u) Psi(u) int_0^u Psi du du = pbar_c^2/(2 V^2),  D = t_inc - t_m
 *   eq. 69   D = sqrt(rho) pbar_c/V (eps = eps1 of eq. 10), or (1-rho) sqrt(rho) pbar_c/V
 *            (eps = eta delta00/V of eq. 66, eta = (1-rho)/tau_R for the standard solid)
 *   eq. 79   a^2 = a_m^2 (1 - V (t - t_inc)/(rho delta00)), t_inc from eq. 69
 *   eq. 90   (a_m^2 - a^2)/a_m^2 = gamma V (t - t_inc)/delta00, gamma = 1/rho (Schapery), with the
 *            numeric t_inc; gamma = 1 (SLP, eq. 6, exact)
 *   eq. 85   Q(t_inc) = Q(t_m) - pi a_m^2 p_c/sqrt(rho),  eq. 86  Q(t_m) = Q_s; Q_off = Q(t_inc)
 *   eq. 87   delta0(t_inc) = delta00 - sqrt(rho) pbar_c
 *   eq. 89   t_end = t_inc + rho delta00/V
 *   derived here (not in the paper): for pbar_c < sqrt(rho) delta00 the fast-unloading pull-off is
 *            smooth, Q_off = -pi k_inf R pbar_c^2/rho.
 *
 * Usage: setae_asymptotics OUTDIR   (CSV files into OUTDIR; progress on stderr). */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_math.h>
#include <gsl/gsl_roots.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "setae/error.h"
#include "setae/formulas.h"
#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/reference.h"
#include "setae/scene.h"
#include "setae/solver.h"

/* units: mm, s, N */
static const double KK = 0.02;  /* k_inf [N/mm^3] */
static const double RR = 3.0;   /* R [mm] */
static const double D00 = 0.05; /* delta00 [mm] */
static const double TAU = 1.0;  /* tau_R [s] */
static const double RTOL_HI = 1e-11, RTOL_LO = 1e-9;
static const size_t NOUT = 1201; /* output times on the unloading stage */

static const char *outdir = ".";
static FILE *open_csv(const char *name) {
  char path[4096];
  snprintf(path, sizeof path, "%s/%s", outdir, name);
  FILE *f = fopen(path, "w");
  if (!f) {
    fprintf(stderr, "asymptotics: cannot write %s\n", path);
    exit(1);
  }
  return f;
}

static void die(const char *msg) {
  fprintf(stderr, "asymptotics: error: %s\n", msg);
  exit(1);
}

/* ------------------------------------------------------------------------------------------ */
/* a case and one run of the solver */

typedef struct {
  int law;           /* SETAE_ADHESION_SCHAPERY or SETAE_ADHESION_SLP */
  double rho, P;     /* P = pbar_c/delta00 (Schapery), = dl_max/delta00 (SLP) */
  double eps1, tm;   /* eps1 = delta00/(V tau_R) (eq. 10), t_m [s] */
} case_t;

static double case_V(const case_t *c) { return D00 / (c->eps1 * TAU); }

typedef struct {
  double rtol;
  setae_summary S;
  size_t n; /* rows with t >= t_m */
  double *t, *a2, *Q, *d;
  int *ev;
} run_t;

static void run_free(run_t *r) {
  free(r->t);
  free(r->a2);
  free(r->Q);
  free(r->d);
  free(r->ev);
  memset(r, 0, sizeof *r);
}

/* Returns 0 on success, a setae status otherwise (message on stderr). */
static int do_run(const case_t *c, const setae_material *m, double rtol, size_t nout,
                  const double *tout, run_t *out, int quiet) {
  setae_scene *sc = NULL;
  setae_protocol *p = NULL;
  setae_solver *sv = NULL;
  memset(out, 0, sizeof *out);
  int st = setae_scene_create(&sc);
  st = st ? st : setae_scene_set_material(sc, m);
  st = st ? st : setae_scene_set_winkler(sc, KK);
  st = st ? st : setae_scene_set_sphere(sc, RR);
  st = st ? st
          : setae_protocol_create_step_hold_retract(SETAE_CONTROL_DISPLACEMENT, D00, c->tm,
                                                    case_V(c), &p);
  st = st ? st : setae_scene_set_protocol(sc, p);
  st = st ? st
          : (c->law == SETAE_ADHESION_SLP ? setae_scene_set_adhesion_slp(sc, c->P * D00)
                                          : setae_scene_set_adhesion_schapery(sc, c->P * D00 * KK));
  st = st ? st : setae_scene_set_output(sc, 2, NAN);
  st = st ? st : setae_solver_create(sc, &sv);
  st = st ? st : setae_solver_set_rtol(sv, rtol);
  st = st ? st : setae_solver_set_max_steps(sv, 400000);
  st = st ? st : (tout ? setae_solver_set_output_times(sv, nout, tout) : 0);
  st = st ? st : setae_solver_run(sv);
  if (st) {
    if (!quiet)
      fprintf(stderr, "asymptotics:   run failed (rtol %g): %s %s\n", rtol, setae_strerror(st),
              sv ? setae_solver_message(sv) : "");
  } else {
    out->rtol = rtol;
    out->S = *setae_solver_summary(sv);
    const setae_row *rw = setae_solver_rows(sv);
    size_t nr = setae_solver_nrows(sv), k0 = 0;
    while (k0 < nr && rw[k0].t < c->tm) k0++;
    out->n = nr - k0;
    out->t = malloc((out->n + 1) * sizeof *out->t);
    out->a2 = malloc((out->n + 1) * sizeof *out->a2);
    out->Q = malloc((out->n + 1) * sizeof *out->Q);
    out->d = malloc((out->n + 1) * sizeof *out->d);
    out->ev = malloc((out->n + 1) * sizeof *out->ev);
    if (!out->t || !out->a2 || !out->Q || !out->d || !out->ev) die("out of memory");
    for (size_t k = 0; k < out->n; k++) {
      const setae_row *q = &rw[k0 + k];
      out->t[k] = q->t;
      out->a2[k] = q->a * q->a;
      out->Q[k] = q->Q;
      out->d[k] = q->delta;
      out->ev[k] = q->is_event;
    }
  }
  setae_solver_free(&sv);
  setae_protocol_free(&p);
  setae_scene_free(&sc);
  return st;
}

/* Converged numerics: rtol 1e-11. If IDA cannot finish there (IDA_TOO_MUCH_WORK just after t_inc:
 * the solver's time is absolute, so delta0(t) = delta00 - V (t - t_m) carries a rounding noise of
 * V ulp(t_m), i.e. a relative noise ulp(t_m)/(eps1 tau_R) = 3.6e-11 at t_m = 30 s, eps1 = 1e-4,
 * above rtol), the finest of 3e-11 and 1e-10 that finishes; the rtol used is written out. */
static int run_converged(const case_t *c, const setae_material *m, size_t nout, const double *tout,
                         run_t *out) {
  const double rts[] = {RTOL_HI, 3e-11, 1e-10};
  for (size_t i = 0; i < 3; i++) {
    if (do_run(c, m, rts[i], nout, tout, out, 0) == 0) {
      if (i > 0) fprintf(stderr, "asymptotics:   note: converged run at rtol %g\n", rts[i]);
      return 0;
    }
  }
  return 1;
}

/* ------------------------------------------------------------------------------------------ */
/* eq. 61 by quadrature: the library's (setae/formulas.h), one implementation for setae formulas
 * and this program */

/* F(D) = int_0^D Phi(D - u) Psi(u) int_0^u Psi du */
static double eq61_F(const setae_material *m, double D) {
  double F = setae_formulas_eq61_F(m, D);
  if (!isfinite(F)) die("eq. 61 quadrature failed");
  return F;
}

/* D = t_inc - t_m from eq. 61: F(D) = pbar_c^2/(2 V^2) */
static double eq61_dinc(const setae_material *m, double pbar, double V) {
  double D = NAN;
  if (setae_formulas_eq61(m, pbar, V, &D)) die("eq. 61: no root");
  return D;
}

/* ------------------------------------------------------------------------------------------ */
/* metrics of a run */

typedef struct {
  double dinc, delta_inc, Q_m, Q_inc, Q_off, t_off, dur, tend; /* dur = t_end - t_inc, tend from t_m */
  int kink;
  double gamma;   /* least-squares slope of (a_m^2 - a^2)/a_m^2 against V (t - t_inc)/delta00 */
  double a2_mid;  /* a^2/a_m^2 at t_mid */
  double e79;     /* max |a^2/a_m^2 - eq. 79| over the rows (t_inc from eq. 69) */
  double e90;     /* max |a^2/a_m^2 - eq. 90| over the rows (numeric t_inc) */
  double e6;      /* SLP: max |a^2/a_m^2 - eq. 6| with t_inc = t_m + dl_max/V */
} metrics_t;

static double clip01(double x) { return x < 0 ? 0 : (x > 1 ? 1 : x); }

static void metrics(const case_t *c, const run_t *r, double t_mid, double tinc69, metrics_t *o) {
  const double V = case_V(c), sm = 2 * RR * D00, tm = c->tm;
  const setae_summary *S = &r->S;
  /* event times on the unloading clock (exact; t_inc - t_m would carry ulp(t_m) = 3.6e-15 s,
   * 1.1e-9 of the shortest incubation here) */
  o->dinc = S->dt_inc;
  o->delta_inc = S->delta_inc;
  o->Q_m = S->Q_m;
  o->Q_inc = S->Q_inc;
  o->Q_off = S->Q_pulloff;
  o->t_off = S->t_pulloff;
  o->kink = S->pulloff_at_kink;
  o->dur = S->dt_end - S->dt_inc;
  o->tend = S->dt_end;
  double sxy = 0, sxx = 0;
  o->a2_mid = NAN;
  o->e79 = o->e90 = o->e6 = 0;
  const double g = c->law == SETAE_ADHESION_SLP ? 1.0 : 1.0 / c->rho;
  const double tinc6 = tm + c->P * D00 / V;
  for (size_t k = 0; k < r->n; k++) {
    const double t = r->t[k], y = r->a2[k] / sm;
    if (!r->ev[k] && t > S->t_inc && t < S->t_end) {
      double x = V * (t - S->t_inc) / D00;
      sxy += x * (1 - y);
      sxx += x * x;
    }
    if (!r->ev[k] && t == t_mid) o->a2_mid = y;
    double f79 = t <= tinc69 ? 1 : clip01(1 - V * (t - tinc69) / (c->rho * D00));
    double f90 = t <= S->t_inc ? 1 : clip01(1 - g * V * (t - S->t_inc) / D00);
    double f6 = t <= tinc6 ? 1 : clip01(1 - V * (t - tinc6) / D00);
    o->e79 = fmax(o->e79, fabs(y - f79));
    o->e90 = fmax(o->e90, fabs(y - f90));
    o->e6 = fmax(o->e6, fabs(y - f6));
  }
  o->gamma = sxy / sxx;
}

/* ------------------------------------------------------------------------------------------ */
/* the formulas */

enum {
  F61, F69E1, F69E, F79, F90, F85, F85OFF, F86, F87, F89, F8969, FWEAK, NF
};
static const char *fname[NF] = {"eq61",     "eq69_eps1", "eq69_eps66", "eq79",   "eq90",
                                "eq85_Qinc", "eq85_Qoff", "eq86",      "eq87",   "eq89",
                                "eq89_69",  "weak_Qoff"};

typedef struct {
  case_t c;
  double rtol_hi;
  long steps_hi, steps_lo;
  metrics_t hi, lo;
  double sc_a2; /* max |a^2_hi - a^2_lo|/a_m^2 over common output times */
  double d61;   /* eq. 61 quadrature */
  double f[NF], ratio[NF], err[NF], sc[NF];
  double e69_vs61, e87_vs61; /* eq. 69 (eps1) and eq. 87 against the eq. 61 quadrature */
} result_t;

static double rel(double a, double b) { return fabs(a - b) / fabs(b); }

/* Runs one Schapery case: probe (rtol 1e-9), then the output-time runs at rtol_hi and 1e-9. */
static int schapery_case(const case_t *c, result_t *R) {
  memset(R, 0, sizeof *R);
  R->c = *c;
  setae_material *m = NULL;
  if (setae_material_create_standard_solid(c->rho, TAU, &m)) die("material");
  const double V = case_V(c), pbar = c->P * D00, sr = sqrt(c->rho), tm = c->tm;
  const double d69 = sr * pbar / V;
  const double tinc69 = tm + d69, tend_f = tinc69 + c->rho * D00 / V;
  run_t probe, hi, lo;
  if (do_run(c, m, RTOL_LO, 0, NULL, &probe, 0)) {
    setae_material_free(&m);
    return 1;
  }
  const double t_mid = 0.5 * (probe.S.t_inc + probe.S.t_end);
  const double T = tm + 1.05 * fmax(probe.S.t_end - tm, tend_f - tm);
  double *tout = malloc((NOUT + 1) * sizeof *tout);
  if (!tout) die("out of memory");
  size_t n = 0;
  for (size_t k = 0; k < NOUT; k++) { /* uniform on [t_m, T], with t_mid inserted */
    double t = tm + (T - tm) * (double)k / (double)(NOUT - 1);
    if (n > 0 && tout[n - 1] < t_mid && t > t_mid) tout[n++] = t_mid;
    tout[n++] = t;
  }
  run_free(&probe);
  int ok = run_converged(c, m, n, tout, &hi) == 0;
  R->rtol_hi = hi.rtol;
  if (!ok || do_run(c, m, RTOL_LO, n, tout, &lo, 0)) {
    free(tout);
    setae_material_free(&m);
    if (ok) run_free(&hi);
    return 1;
  }
  metrics(c, &hi, t_mid, tinc69, &R->hi);
  metrics(c, &lo, t_mid, tinc69, &R->lo);
  R->steps_hi = hi.S.steps;
  R->steps_lo = lo.S.steps;
  /* a^2 self-convergence on the common output times */
  const double sm = 2 * RR * D00;
  R->sc_a2 = 0;
  for (size_t i = 0, j = 0; i < hi.n; i++) {
    if (hi.ev[i]) continue;
    while (j < lo.n && (lo.ev[j] || lo.t[j] < hi.t[i])) j++;
    if (j < lo.n && lo.t[j] == hi.t[i]) R->sc_a2 = fmax(R->sc_a2, fabs(hi.a2[i] - lo.a2[j]) / sm);
  }
  R->d61 = eq61_dinc(m, pbar, V);

  /* formula values: the library's closed forms (setae/formulas.h), except eq. 79 (here the
   * debonded fraction at t_mid) and the eps of eq. 66 reading, which only this program tests */
  setae_formulas_params fp;
  if (setae_formulas_params_set(m, SETAE_ADHESION_SCHAPERY, KK, RR, D00, tm, V, pbar * KK, &fp))
    die("formula parameters");
  const metrics_t *H = &R->hi, *L = &R->lo;
  R->f[F61] = R->d61;
  R->f[F69E1] = setae_formulas_value(SETAE_FORMULA_EQ69, &fp);
  R->f[F69E] = (1 - c->rho) * d69; /* tau_R eta = 1 - rho */
  R->f[F79] = clip01(1 - V * (t_mid - tinc69) / (c->rho * D00)); /* a^2/a_m^2 at t_mid */
  R->f[F90] = setae_formulas_value(SETAE_FORMULA_EQ90, &fp);
  R->f[F85] = setae_formulas_value(SETAE_FORMULA_EQ85, &fp);
  R->f[F85OFF] = R->f[F85];
  R->f[F86] = setae_formulas_value(SETAE_FORMULA_EQ86, &fp);
  R->f[F87] = setae_formulas_value(SETAE_FORMULA_EQ87, &fp);
  R->f[F89] = setae_formulas_value(SETAE_FORMULA_EQ89, &fp);
  R->f[F8969] = setae_formulas_value(SETAE_FORMULA_EQ89_69, &fp);
  R->f[FWEAK] = c->P < sr ? setae_formulas_value(SETAE_FORMULA_E8, &fp) : NAN;
  /* numeric counterparts, hi and lo */
  double nh[NF], nl[NF];
  nh[F61] = nh[F69E1] = nh[F69E] = H->dinc;
  nl[F61] = nl[F69E1] = nl[F69E] = L->dinc;
  nh[F79] = 1 - H->a2_mid; /* debonded fraction at t_mid */
  nl[F79] = 1 - L->a2_mid;
  nh[F90] = H->gamma;
  nl[F90] = L->gamma;
  nh[F85] = H->Q_inc;
  nl[F85] = L->Q_inc;
  nh[F85OFF] = nh[FWEAK] = H->Q_off;
  nl[F85OFF] = nl[FWEAK] = L->Q_off;
  nh[F86] = H->Q_m;
  nl[F86] = L->Q_m;
  nh[F87] = H->delta_inc;
  nl[F87] = L->delta_inc;
  nh[F89] = H->dur;
  nl[F89] = L->dur;
  nh[F8969] = H->tend;
  nl[F8969] = L->tend;
  for (int i = 0; i < NF; i++) {
    double fv = i == F79 ? 1 - R->f[F79] : R->f[i];
    R->ratio[i] = fv / nh[i];
    R->err[i] = fabs(R->ratio[i] - 1);
    R->sc[i] = rel(nl[i], nh[i]);
  }
  /* eq. 79: the error is the max norm of a^2/a_m^2 over the unloading history */
  R->err[F79] = H->e79;
  R->sc[F79] = R->sc_a2;
  R->e69_vs61 = rel(d69, R->d61);
  R->e87_vs61 = rel(D00 - sr * pbar, D00 - V * R->d61);
  run_free(&hi);
  run_free(&lo);
  free(tout);
  setae_material_free(&m);
  return 0;
}

static void result_header(FILE *f) {
  fprintf(f, "rho,pbar_over_delta00,eps1,t_m_over_tau,V,pbar_c,p_c,eps_eq66,incub_over_tau,"
             "rtol_hi,steps_hi,steps_lo,");
  fprintf(f, "dinc_num,delta_inc_num,Q_m_num,Q_inc_num,Q_off_num,t_off_minus_t_m,pulloff_at_kink,"
             "dur_num,tend_minus_t_m_num,gamma_fit_num,a2_mid_num,e79_maxnorm,e90_maxnorm,");
  fprintf(f, "dinc_lo,Q_inc_lo,Q_off_lo,sc_a2,");
  for (int i = 0; i < NF; i++) fprintf(f, "f_%s,", fname[i]);
  for (int i = 0; i < NF; i++) fprintf(f, "ratio_%s,", fname[i]);
  for (int i = 0; i < NF; i++) fprintf(f, "err_%s,", fname[i]);
  for (int i = 0; i < NF; i++) fprintf(f, "sc_%s,", fname[i]);
  fprintf(f, "err_eq69_eps1_vs_eq61,err_eq87_vs_eq61,abs_tinc_err_vs_eq61_s\n");
}

static void result_row(FILE *f, const result_t *R) {
  const case_t *c = &R->c;
  const double V = case_V(c);
  fprintf(f, "%.6g,%.6g,%.6g,%.6g,%.10g,%.10g,%.10g,%.10g,%.10g,%.3g,%ld,%ld,", c->rho, c->P,
          c->eps1, c->tm / TAU, V, c->P * D00, c->P * D00 * KK, (1 - c->rho) / TAU * D00 / V,
          sqrt(c->rho) * c->P * D00 / V / TAU, R->rtol_hi, R->steps_hi, R->steps_lo);
  const metrics_t *H = &R->hi;
  fprintf(f, "%.15g,%.15g,%.15g,%.15g,%.15g,%.15g,%d,%.15g,%.15g,%.15g,%.15g,%.6e,%.6e,", H->dinc,
          H->delta_inc, H->Q_m, H->Q_inc, H->Q_off, H->t_off - c->tm, H->kink, H->dur, H->tend,
          H->gamma, H->a2_mid, H->e79, H->e90);
  fprintf(f, "%.15g,%.15g,%.15g,%.6e,", R->lo.dinc, R->lo.Q_inc, R->lo.Q_off, R->sc_a2);
  for (int i = 0; i < NF; i++) fprintf(f, "%.15g,", R->f[i]);
  for (int i = 0; i < NF; i++) fprintf(f, "%.15g,", R->ratio[i]);
  for (int i = 0; i < NF; i++) fprintf(f, "%.6e,", R->err[i]);
  for (int i = 0; i < NF; i++) fprintf(f, "%.6e,", R->sc[i]);
  fprintf(f, "%.6e,%.6e,%.6e\n", R->e69_vs61, R->e87_vs61, fabs(R->hi.dinc - R->d61));
}

/* ------------------------------------------------------------------------------------------ */
/* observed orders */

/* numerical uncertainty of a formula error: the self-convergence (rtol 1e-9 against the converged
 * run) or the converged run's own error in t_inc - t_m against the exact eq. 61, whichever is
 * larger (the latter is the resolution of the event on the unloading clock, t - t_m, which the summary
 * gives exactly as dt_inc) */
static double uncertainty(const result_t *R, int fi) { return fmax(R->sc[fi], R->err[F61]); }

/* least-squares slope of log10(err) against log10(eps1) over the points i0..i0+2 (one decade of
 * the half-decade grid); R sorted by eps1 descending */
static double slope3(const result_t *R, size_t i0, int fi) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t i = i0; i < i0 + 3; i++) {
    double x = log10(R[i].c.eps1), y = log10(R[i].err[fi]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (3 * sxy - sx * sy) / (3 * sxx - sx * sx);
}

static void write_orders(FILE *f, const result_t *R, size_t n, int header) {
  if (header)
    fprintf(f, "formula,rho,pbar_over_delta00,t_m_over_tau,eps1_min,order_last_decade,"
               "resolved_decade_eps1_lo,resolved_decade_eps1_hi,order_resolved_decade,"
               "ratio_at_eps1_min,err_at_eps1_min,uncertainty_at_eps1_min,err_over_uncertainty,"
               "converges\n");
  const result_t *b = &R[n - 1];
  for (int i = 0; i < NF; i++) {
    if (i == FWEAK && isnan(b->f[FWEAK])) continue;
    double ord_last = slope3(R, n - 3, i), ord = NAN, lo = NAN, hi = NAN;
    /* the last decade whose three points all have err >= 10 x uncertainty */
    for (size_t i0 = n - 3; i0 + 1 > 0; i0--) {
      int okd = 1;
      for (size_t k = i0; k < i0 + 3; k++) okd &= R[k].err[i] >= 10 * uncertainty(&R[k], i);
      if (okd) {
        ord = slope3(R, i0, i);
        lo = R[i0 + 2].c.eps1;
        hi = R[i0].c.eps1;
        break;
      }
      if (i0 == 0) break;
    }
    const double ratio = b->ratio[i], u = uncertainty(b, i);
    /* converges: the error falls (order >= 0.5 over the resolved decade) and the ratio is within
     * 1 % of 1 at the smallest eps1; eq. 61 is exact (no small parameter), eq. 86 depends on the
     * dwell only */
    const char *conv;
    if (i == F61 || i == F86)
      conv = b->err[i] < 1e-6 ? "exact" : "no";
    else
      conv = (ord >= 0.5 && fabs(ratio - 1) < 1e-2) ? "yes" : "no";
    fprintf(f, "%s,%.6g,%.6g,%.6g,%.3g,%.4f,%.3g,%.3g,%.4f,%.12g,%.4e,%.4e,%.4g,%s\n", fname[i],
            b->c.rho, b->c.P, b->c.tm / TAU, b->c.eps1, ord_last, lo, hi, ord, ratio, b->err[i], u,
            b->err[i] / u, conv);
  }
}

/* ------------------------------------------------------------------------------------------ */

int main(int argc, char **argv) {
  if (argc != 2) {
    fprintf(stderr, "usage: %s OUTDIR\n", argv[0]);
    return 2;
  }
  outdir = argv[1];
  gsl_set_error_handler_off();
  clock_t c0 = clock();
  const double rhos[] = {0.1, 0.5}, Ps[] = {0.1, 1.0, 10.0};
  enum { NE = 9 };
  double eps1s[NE];
  for (int k = 0; k < NE; k++) eps1s[k] = pow(10.0, -0.5 * k);

  /* ---- 1. the eps1 sweep at t_m = 30 tau_R; plus t_m = 10 tau_R for rho = 0.1, P = 1 ---- */
  FILE *fs = open_csv("sweep.csv"), *fo = open_csv("orders.csv");
  result_header(fs);
  int first = 1;
  for (int dw = 0; dw < 2; dw++) {
    for (size_t i = 0; i < 2; i++)
      for (size_t j = 0; j < 3; j++) {
        if (dw == 1 && !(i == 0 && j == 1)) continue;
        const double tm = dw == 0 ? 30 * TAU : 10 * TAU;
        result_t R[NE];
        for (int k = 0; k < NE; k++) {
          case_t c = {SETAE_ADHESION_SCHAPERY, rhos[i], Ps[j], eps1s[k], tm};
          fprintf(stderr, "asymptotics: schapery rho %g pbar_c/delta00 %g eps1 %.3g t_m %g\n",
                  c.rho, c.P, c.eps1, c.tm);
          if (schapery_case(&c, &R[k])) die("a Schapery run failed");
          result_row(fs, &R[k]);
        }
        write_orders(fo, R, NE, first);
        first = 0;
      }
  }
  fclose(fs);
  fclose(fo);

  /* ---- 2. strong adhesion: the kind of pull-off and Q_off against pbar_c/delta00 ---- */
  {
    FILE *f = open_csv("strong.csv");
    result_header(f);
    const double Pst[] = {0.03, 0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 1, 1.5, 2, 3, 5, 10, 30, 100};
    const double e1st[] = {1e-2, 1e-3};
    for (size_t i = 0; i < 2; i++)
      for (size_t e = 0; e < 2; e++)
        for (size_t j = 0; j < sizeof Pst / sizeof Pst[0]; j++) {
          case_t c = {SETAE_ADHESION_SCHAPERY, rhos[i], Pst[j], e1st[e], 30 * TAU};
          fprintf(stderr, "asymptotics: strong rho %g pbar_c/delta00 %g eps1 %g\n", c.rho, c.P,
                  c.eps1);
          result_t R;
          if (schapery_case(&c, &R)) die("a Schapery run failed");
          result_row(f, &R);
        }
    fclose(f);
  }

  /* ---- 3. SLP: eq. 6 (and eq. 90 with gamma = 1) is exact ---- */
  {
    FILE *f = open_csv("slp_exact.csv");
    fprintf(f, "rho,dlmax_over_delta00,eps1,t_m_over_tau,rtol,steps,dinc_num,dinc_eq5,err_dinc,"
               "dur_num,dur_eq6,err_dur,gamma_fit_num,err_gamma,e6_maxnorm\n");
    const double e1s[] = {100, 1, 1e-2, 1e-4};
    for (size_t i = 0; i < 2; i++)
      for (size_t j = 0; j < 3; j++)
        for (size_t e = 0; e < 4; e++) {
          case_t c = {SETAE_ADHESION_SLP, rhos[i], Ps[j], e1s[e], 30 * TAU};
          const double V = case_V(&c);
          fprintf(stderr, "asymptotics: slp rho %g dl_max/delta00 %g eps1 %g\n", c.rho, c.P,
                  c.eps1);
          setae_material *m = NULL;
          if (setae_material_create_standard_solid(c.rho, TAU, &m)) die("material");
          const double tinc = c.tm + c.P * D00 / V, tend = tinc + D00 / V;
          double tout[NOUT];
          for (size_t k = 0; k < NOUT; k++)
            tout[k] = c.tm + 1.05 * (tend - c.tm) * (double)k / (double)(NOUT - 1);
          run_t r;
          if (run_converged(&c, m, NOUT, tout, &r)) die("an SLP run failed");
          metrics_t M;
          metrics(&c, &r, NAN, tinc, &M);
          fprintf(f, "%g,%g,%g,%g,%g,%ld,%.15g,%.15g,%.3e,%.15g,%.15g,%.3e,%.15g,%.3e,%.3e\n",
                  c.rho, c.P, c.eps1, c.tm, r.rtol, r.S.steps, M.dinc, c.P * D00 / V,
                  rel(M.dinc, c.P * D00 / V), M.dur, D00 / V, rel(M.dur, D00 / V), M.gamma,
                  fabs(M.gamma - 1), M.e6);
          run_free(&r);
          setae_material_free(&m);
        }
    fclose(f);
  }

  /* ---- 4. SLP against Schapery with dl_max = pbar_c (Section 5.4), rho = 0.1, pbar = delta00 --- */
  {
    FILE *f = open_csv("slp_vs_schapery.csv");
    fprintf(f, "law,rho,pbar_over_delta00,eps1,t_m_over_tau,dinc_num,Q_inc_over_Qs,"
               "t_off_minus_t_m,Q_off_over_Qs,pulloff_at_kink,dur_num,tend_minus_t_m,gamma_fit,"
               "max_da2_vs_other_law,max_dQ_over_Qs_vs_other_law\n");
    const double e1c[] = {1000, 100, 10, 1, 0.1, 0.01};
    const double rho = 0.1, P = 1.0, Qs = M_PI * KK * RR * D00 * D00, sm = 2 * RR * D00;
    setae_material *m = NULL;
    if (setae_material_create_standard_solid(rho, TAU, &m)) die("material");
    for (size_t e = 0; e < sizeof e1c / sizeof e1c[0]; e++) {
      case_t cs[2] = {{SETAE_ADHESION_SLP, rho, P, e1c[e], 30 * TAU},
                      {SETAE_ADHESION_SCHAPERY, rho, P, e1c[e], 30 * TAU}};
      const double V = case_V(&cs[0]), tm = cs[0].tm;
      fprintf(stderr, "asymptotics: slp vs schapery eps1 %g\n", e1c[e]);
      run_t pr[2], r[2];
      for (int l = 0; l < 2; l++)
        if (do_run(&cs[l], m, RTOL_LO, 0, NULL, &pr[l], 0)) die("probe failed");
      double T = tm + 1.05 * fmax(pr[0].S.t_end - tm, pr[1].S.t_end - tm);
      run_free(&pr[0]);
      run_free(&pr[1]);
      double tout[NOUT];
      for (size_t k = 0; k < NOUT; k++) tout[k] = tm + (T - tm) * (double)k / (double)(NOUT - 1);
      for (int l = 0; l < 2; l++)
        if (run_converged(&cs[l], m, NOUT, tout, &r[l])) die("curve run failed");
      double da = 0, dq = 0;
      size_t j[2] = {0, 0};
      /* common output rows (non-event) */
      char name[64];
      snprintf(name, sizeof name, "curves_eps1_%g.csv", e1c[e]);
      FILE *g = open_csv(name);
      fprintf(g, "t_minus_t_m,xi,a_slp_over_am,Q_slp_over_Qs,a_sch_over_am,Q_sch_over_Qs,"
                 "a_eq6_over_am,a_eq79_over_am,debond_slp,debond_sch,x_slp,x_sch\n");
      const double tinc6 = tm + P * D00 / V, tinc69 = tm + sqrt(rho) * P * D00 / V;
      for (;;) {
        for (int l = 0; l < 2; l++)
          while (j[l] < r[l].n && r[l].ev[j[l]]) j[l]++;
        if (j[0] >= r[0].n || j[1] >= r[1].n) break;
        const double t = r[0].t[j[0]];
        if (r[1].t[j[1]] != t) die("output times differ");
        double a0 = r[0].a2[j[0]] / sm, a1 = r[1].a2[j[1]] / sm;
        da = fmax(da, fabs(a0 - a1));
        dq = fmax(dq, fabs(r[0].Q[j[0]] - r[1].Q[j[1]]) / Qs);
        double e6 = t <= tinc6 ? 1 : clip01(1 - V * (t - tinc6) / D00);
        double e79 = t <= tinc69 ? 1 : clip01(1 - V * (t - tinc69) / (rho * D00));
        double xs = V * (t - r[0].S.t_inc) / D00, xc = V * (t - r[1].S.t_inc) / D00;
        fprintf(g, "%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g\n",
                t - tm, V * (t - tm) / D00, sqrt(a0), r[0].Q[j[0]] / Qs, sqrt(a1),
                r[1].Q[j[1]] / Qs, sqrt(e6), sqrt(e79), 1 - a0, 1 - a1, xs, xc);
        j[0]++;
        j[1]++;
      }
      fclose(g);
      for (int l = 0; l < 2; l++) {
        metrics_t M;
        metrics(&cs[l], &r[l], NAN, tinc69, &M);
        fprintf(f, "%s,%g,%g,%g,%g,%.12g,%.12g,%.12g,%.12g,%d,%.12g,%.12g,%.12g,%.6e,%.6e\n",
                l ? "schapery" : "slp", rho, P, e1c[e], tm / TAU, M.dinc, M.Q_inc / Qs,
                M.t_off - tm, M.Q_off / Qs, M.kink, M.dur, M.tend, M.gamma, da, dq);
        run_free(&r[l]);
      }
    }
    setae_material_free(&m);
    fclose(f);
  }

  /* ---- 5. spot checks against the CVODE reference ---- */
  {
    FILE *f = open_csv("reference_spotcheck.csv");
    fprintf(f, "rho,pbar_over_delta00,eps1,t_m_over_tau,dinc_ida,dinc_ref,dinc_eq61,rel_dinc_ida_ref,"
               "rel_dinc_ida_eq61,rel_dinc_ref_eq61,dur_ida,dur_ref,rel_dur,Q_inc_ida,Q_inc_ref,"
               "rel_Q_inc,Q_off_ida,Q_off_ref,rel_Q_off,Q_off_ref_scan2000,rel_Q_off_ida_vs_scan,"
               "a2_mid_ida,a2_mid_ref,abs_a2_mid\n");
    const case_t sp[] = {{SETAE_ADHESION_SCHAPERY, 0.1, 1.0, 1e-2, 30 * TAU},
                         {SETAE_ADHESION_SCHAPERY, 0.5, 10.0, 1e-3, 30 * TAU},
                         {SETAE_ADHESION_SCHAPERY, 0.1, 0.1, 1e-4, 30 * TAU}};
    for (size_t i = 0; i < sizeof sp / sizeof sp[0]; i++) {
      const case_t *c = &sp[i];
      fprintf(stderr, "asymptotics: reference spot check rho %g pbar_c/delta00 %g eps1 %g\n",
              c->rho, c->P, c->eps1);
      setae_material *m = NULL;
      if (setae_material_create_standard_solid(c->rho, TAU, &m)) die("material");
      const double V = case_V(c), sm = 2 * RR * D00;
      setae_reference ref = {m, KK, RR, D00, c->tm, V, 1, c->P * D00 * KK, 1e-12};
      setae_reference_events ev;
      if (setae_reference_solve(&ref, &ev)) die("reference failed");
      const double t_mid = 0.5 * (ev.t_inc + ev.t_end);
      run_t r;
      if (run_converged(c, m, 1, &t_mid, &r)) die("spot-check run failed");
      double a2i = NAN, a2r = NAN;
      for (size_t k = 0; k < r.n; k++)
        if (!r.ev[k] && r.t[k] == t_mid) a2i = r.a2[k] / sm;
      if (setae_reference_area(&ref, t_mid, &a2r)) die("reference area failed");
      a2r /= sm;
      /* the reference's own Q(t), scanned at 2000 points of (t_inc, t_end): a check on its
       * pull-off minimizer */
      double qscan = ev.Q_inc;
      for (int k = 1; k < 2000; k++) {
        double q, t = ev.t_inc + (ev.t_end - ev.t_inc) * k / 2000.0;
        if (setae_reference_force(&ref, t, &q)) die("reference force failed");
        qscan = fmin(qscan, q);
      }
      const double d61 = eq61_dinc(m, c->P * D00, V), di = r.S.dt_inc, dr = ev.x_inc;
      const double ui = r.S.dt_end - r.S.dt_inc, ur = ev.x_end - ev.x_inc;
      fprintf(f,
              "%g,%g,%g,%g,%.15g,%.15g,%.15g,%.3e,%.3e,%.3e,%.15g,%.15g,%.3e,%.15g,%.15g,%.3e,"
              "%.15g,%.15g,%.3e,%.15g,%.3e,%.15g,%.15g,%.3e\n",
              c->rho, c->P, c->eps1, c->tm, di, dr, d61, rel(di, dr), rel(di, d61), rel(dr, d61),
              ui, ur, rel(ui, ur), r.S.Q_inc, ev.Q_inc, rel(r.S.Q_inc, ev.Q_inc), r.S.Q_pulloff,
              ev.Q_pulloff, rel(r.S.Q_pulloff, ev.Q_pulloff), qscan, rel(r.S.Q_pulloff, qscan), a2i,
              a2r, fabs(a2i - a2r));
      run_free(&r);
      setae_material_free(&m);
    }
    fclose(f);
  }

  /* ---- 6. the bounds quoted after eq. 61: F(D)/(D^2/2) against rho, 1/rho, 1/rho^2 ---- */
  {
    FILE *f = open_csv("eq61_bounds.csv");
    fprintf(f, "rho,D_over_tau,F_over_halfD2,rho_lower,inv_rho_paper_upper,inv_rho2_upper\n");
    for (size_t i = 0; i < 2; i++) {
      setae_material *m = NULL;
      if (setae_material_create_standard_solid(rhos[i], TAU, &m)) die("material");
      for (int k = -16; k <= 12; k++) {
        double D = pow(10.0, 0.25 * k) * TAU, F = eq61_F(m, D);
        fprintf(f, "%g,%.6g,%.12g,%g,%g,%g\n", rhos[i], D / TAU, F / (0.5 * D * D), rhos[i],
                1 / rhos[i], 1 / (rhos[i] * rhos[i]));
      }
      setae_material_free(&m);
    }
    fclose(f);
  }
  fprintf(stderr, "asymptotics: done in %.1f s CPU; CSVs in %s\n",
          (double)(clock() - c0) / CLOCKS_PER_SEC, outdir);
  return 0;
}
