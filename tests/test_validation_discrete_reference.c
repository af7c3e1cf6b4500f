/* test_validation_discrete_reference.c: the discrete-array reference (setae/discrete_reference.h)
 * against closed forms computed here from the relaxation function Psi(t) = 1 + sum g_i e^(-t/tau_i)
 * (not from the reference's creep spectrum): one pillar (slp, pc, schapery), independent pillars
 * (none), the correspondence principle on a half-space, and a pc avalanche under a flat punch. */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_roots.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "setae/discrete_reference.h"
#include "setae/error.h"
#include "setae/lattice.h"
#include "setae/material.h"
#include "setae/protocol.h"
#include "testkit.h"

/* the material of every case: two Maxwell arms, rho = 1/8 */
static const double G_[2] = {2.0, 5.0}, TAU_[2] = {10.0, 0.5};

static double psi(double t) {
  double s = 1;
  for (int i = 0; i < 2; i++) s += G_[i] * exp(-t / TAU_[i]);
  return s;
}
static double psi_int(double t) { /* int_0^t Psi */
  double s = t;
  for (int i = 0; i < 2; i++) s -= G_[i] * TAU_[i] * expm1(-t / TAU_[i]);
  return s;
}

/* step-hold-retract: the pillar force per unit E_inf* / c0 of a pillar with gap delta_max - f at 0+,
 * s(t) = Psi(t)(delta_max - f) - V int_0^(t - t_hold) Psi (correspondence, fixed contact) */
typedef struct {
  double dm, f, th, V, off;
} shr_t;
static double shr_s(double t, const shr_t *p) {
  return psi(t) * (p->dm - p->f) - (t > p->th ? p->V * psi_int(t - p->th) : 0.0);
}
static double shr_fn(double t, void *vp) {
  const shr_t *p = vp;
  return shr_s(t, p) + p->off;
}

static double brent(double (*f)(double, void *), void *par, double a, double b) {
  gsl_function F = {f, par};
  gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  if (!s) return NAN;
  double x = NAN;
  if (gsl_root_fsolver_set(s, &F, a, b) == GSL_SUCCESS) {
    int status = GSL_CONTINUE;
    for (int it = 0; it < 300 && status == GSL_CONTINUE; it++) {
      if (gsl_root_fsolver_iterate(s) != GSL_SUCCESS) break;
      status = gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s), 0,
                                      1e-15);
    }
    x = gsl_root_fsolver_root(s);
  }
  gsl_root_fsolver_free(s);
  return x;
}

/* first t > t_hold with s(t) + off = 0 (s decreases on unloading) */
static double shr_root(shr_t p, double off) {
  p.off = off;
  double b = p.th + 1;
  while (shr_fn(b, &p) > 0) b = p.th + 2 * (b - p.th);
  return brent(shr_fn, &p, p.th, b);
}

/* dense Gaussian elimination with partial pivoting: solves A x = b (n x n, copied) */
static void gauss(size_t n, const double *A0, const double *b0, double *x) {
  double *A = xmalloc(n * n * sizeof *A), *b = xmalloc(n * sizeof *b);
  memcpy(A, A0, n * n * sizeof *A);
  memcpy(b, b0, n * sizeof *b);
  for (size_t k = 0; k < n; k++) {
    size_t p = k;
    for (size_t i = k + 1; i < n; i++)
      if (fabs(A[i * n + k]) > fabs(A[p * n + k])) p = i;
    for (size_t j = 0; j < n; j++) {
      const double t = A[k * n + j];
      A[k * n + j] = A[p * n + j];
      A[p * n + j] = t;
    }
    const double t = b[k];
    b[k] = b[p];
    b[p] = t;
    for (size_t i = k + 1; i < n; i++) {
      const double l = A[i * n + k] / A[k * n + k];
      for (size_t j = k; j < n; j++) A[i * n + j] -= l * A[k * n + j];
      b[i] -= l * b[k];
    }
  }
  for (size_t k = n; k-- > 0;) {
    double s = b[k];
    for (size_t j = k + 1; j < n; j++) s -= A[k * n + j] * x[j];
    x[k] = s / A[k * n + k];
  }
  free(A);
  free(b);
}

/* x = A_SS^{-1} b_S on the subset mask (x = 0 elsewhere) */
static void gauss_sub(size_t n, const double *A, const int *in, const double *b, double *x) {
  size_t ns = 0;
  size_t *S = xmalloc(n * sizeof *S);
  for (size_t j = 0; j < n; j++)
    if (in[j]) S[ns++] = j;
  double *As = xmalloc((ns ? ns * ns : 1) * sizeof *As), *bs = xmalloc((ns ? ns : 1) * sizeof *bs),
         *xs = xmalloc((ns ? ns : 1) * sizeof *xs);
  for (size_t a = 0; a < ns; a++) {
    bs[a] = b[S[a]];
    for (size_t c = 0; c < ns; c++) As[a * ns + c] = A[S[a] * n + S[c]];
  }
  if (ns) gauss(ns, As, bs, xs);
  for (size_t j = 0; j < n; j++) x[j] = 0;
  for (size_t a = 0; a < ns; a++) x[S[a]] = xs[a];
  free(S);
  free(As);
  free(bs);
  free(xs);
}

static setae_material *material(void) {
  setae_material *m = NULL;
  if (setae_material_create_prony(2, G_, TAU_, &m)) {
    fprintf(stderr, "material refused\n");
    exit(2);
  }
  return m;
}

static setae_protocol *shr(double dm, double th, double V) {
  setae_protocol *p = NULL;
  if (setae_protocol_create_step_hold_retract(SETAE_CONTROL_DISPLACEMENT, dm, th, V, &p)) {
    fprintf(stderr, "protocol refused\n");
    exit(2);
  }
  return p;
}

static double relerr(double a, double b, double scale) { return fabs(a - b) / scale; }

/* (a), (b): one pillar, backing none: P = (E/c0) s(t), slp detaches at delta0 - f = -dl_max,
 * pc at P = -P_c */
static void one_pillar(setae_adhesion_law law, double f) {
  const double E = 2, c0 = 3, dm = 0.1, th = 5, V = 0.02, dl = 0.05, Pc = 0.05;
  setae_material *m = material();
  setae_protocol *pr = shr(dm, th, V);
  const double C = 0;
  enum { NT = 7 };
  double times[NT] = {0, 1, 3, th, 6, 8, 9.5};
  double Q[NT], P[NT];
  setae_discrete_reference in = {1, NULL, NULL, &f, c0, &C, E, m, pr, law, Pc, dl, 1e-12, NAN,
                                 NT, times};
  setae_discrete_reference_summary s;
  int st = setae_discrete_reference_run(&in, &s, Q, P);
  CHECK(st == SETAE_OK);
  shr_t sp = {dm, f, th, V, 0};
  const double K = E / c0, Qscale = K * psi(0) * (dm - f);
  const double t_exact = law == SETAE_ADHESION_SLP ? th + (dm - f + dl) / V : shr_root(sp, Pc / K);
  printf("one pillar law %d f %g: t_inc %.15g exact %.15g (rel %.2e), steps %ld\n", (int)law, f,
         s.t_inc, t_exact, fabs(s.t_inc - t_exact) / t_exact, s.steps);
  CHECK_CLOSE(s.t_inc, t_exact, 1e-11);
  CHECK_CLOSE(s.t_end, t_exact, 1e-11);
  CHECK_CLOSE(s.Q_m, K * shr_s(th, &sp), 1e-10);
  CHECK(s.detach_instants == 1 && s.largest_avalanche == 1 && s.detached == 1);
  CHECK(s.touch_events == 1);
  CHECK(s.pulloff_at_event == 1);
  const double Qoff = law == SETAE_ADHESION_SLP ? K * shr_s(t_exact, &sp) : -Pc;
  CHECK(relerr(s.Q_pulloff, Qoff, Qscale) < 1e-9);
  double emax = 0;
  for (int k = 0; k < NT; k++) {
    const double want = times[k] < t_exact ? K * shr_s(times[k], &sp) : 0.0;
    emax = fmax(emax, relerr(Q[k], want, Qscale));
    CHECK(Q[k] == P[k]);
  }
  printf("  max |Q - exact|/Q(0+) = %.2e\n", emax);
  CHECK(emax < 1e-10);
  setae_protocol_free(&pr);
  setae_material_free(&m);
}

/* (f) schapery, one pillar: rho P^2 + int_{t0}^t Phi'(t - tau) P(tau)^2 dtau = P_c^2, with Phi'
 * from the LIBRARY's interconversion (setae_material_h/theta; the reference uses its own) and the
 * memory integral by adaptive quadrature */
typedef struct {
  const setae_material *m;
  shr_t sp;
  double K, t, t0, Pc;
} sch_t;
static double sch_integrand(double tau, void *vp) {
  const sch_t *q = vp;
  const double P = q->K * shr_s(tau, &q->sp);
  return setae_material_creep_rate(q->m, q->t - tau) * P * P;
}
static double sch_fn(double t, void *vp) {
  sch_t *q = vp;
  q->t = t;
  const double P = q->K * shr_s(t, &q->sp);
  gsl_integration_workspace *w = gsl_integration_workspace_alloc(200);
  double I = 0, err = 0;
  gsl_function F = {sch_integrand, q};
  if (!w || gsl_integration_qag(&F, q->t0, t, 0, 1e-13, 200, GSL_INTEG_GAUSS41, w, &I, &err))
    I = NAN;
  gsl_integration_workspace_free(w);
  return (setae_material_rho(q->m) * P * P + I) / (q->Pc * q->Pc) - 1;
}

static void one_pillar_schapery(void) {
  const double E = 2, c0 = 3, dm = 0.1, th = 5, V = 0.02, Pc = 0.05, f = 0.02;
  setae_material *m = material();
  setae_protocol *pr = shr(dm, th, V);
  const double C = 0;
  setae_discrete_reference in = {1, NULL, NULL, &f, c0, &C, E, m, pr, SETAE_ADHESION_SCHAPERY, Pc,
                                 0, 1e-12, NAN, 0, NULL};
  setae_discrete_reference_summary s;
  CHECK(setae_discrete_reference_run(&in, &s, NULL, NULL) == SETAE_OK);
  sch_t q = {m, {dm, f, th, V, 0}, E / c0, 0, 0, Pc};
  q.t0 = shr_root(q.sp, 0);
  const double t_hi = shr_root(q.sp, Pc / (q.K * sqrt(setae_material_rho(m))));
  const double t_exact = brent(sch_fn, &q, q.t0, t_hi);
  printf("schapery one pillar: t0 %.12g, t_inc %.15g exact %.15g (rel %.2e)\n", q.t0, s.t_inc,
         t_exact, fabs(s.t_inc - t_exact) / t_exact);
  CHECK(t_exact > q.t0 && t_exact < t_hi);
  CHECK_CLOSE(s.t_inc, t_exact, 1e-9);
  CHECK(s.detach_instants == 1 && s.detached == 1);
  CHECK(relerr(s.Q_pulloff, q.K * shr_s(t_exact, &q.sp), Pc) < 1e-8);
  setae_protocol_free(&pr);
  setae_material_free(&m);
}

/* sites of a hexagonal patch; f = r^2/(2R) */
static setae_lattice_sites *hex_patch(double radius) {
  setae_lattice_sites *L = NULL;
  if (setae_lattice_create(SETAE_LATTICE_HEXAGONAL, 1.0, radius, &L)) {
    fprintf(stderr, "lattice refused\n");
    exit(2);
  }
  return L;
}

/* (c) law none, N independent pillars under a sphere: each pillar's own closed form */
static void independent_pillars(void) {
  const double E = 1.5, c0 = 2, dm = 0.1, th = 4, V = 0.01, R = 18;
  setae_lattice_sites *L = hex_patch(2.6);
  const size_t n = setae_lattice_n(L);
  const double *x = setae_lattice_x(L), *y = setae_lattice_y(L);
  double *f = xmalloc(n * sizeof *f), *C = xmalloc(n * n * sizeof *C), *td = xmalloc(n * sizeof *td);
  for (size_t j = 0; j < n; j++) {
    f[j] = (x[j] * x[j] + y[j] * y[j]) / (2 * R);
    for (size_t k = 0; k < n; k++) C[j * n + k] = j == k ? c0 : 0.0;
  }
  setae_material *m = material();
  setae_protocol *pr = shr(dm, th, V);
  enum { NT = 9 };
  double times[NT] = {0, 2, th, 5, 6, 7, 8, 9, 11};
  double Q[NT];
  setae_discrete_reference in = {n, x, y, f, c0, C, E, m, pr, SETAE_ADHESION_NONE, 0, 0, 1e-12,
                                 NAN, NT, times};
  setae_discrete_reference_summary s;
  CHECK(setae_discrete_reference_run(&in, &s, Q, NULL) == SETAE_OK);
  /* exact: pillars with f < dm touch at 0+ and detach at P_j = 0 */
  const double K = E / c0;
  double tinc = INFINITY, tend = -INFINITY, Qscale = 0;
  size_t ntouch = 0, ninst = 0, largest = 0;
  for (size_t j = 0; j < n; j++) {
    td[j] = NAN;
    if (!(f[j] < dm)) continue;
    ntouch++;
    shr_t sp = {dm, f[j], th, V, 0};
    td[j] = shr_root(sp, 0);
    tinc = fmin(tinc, td[j]);
    tend = fmax(tend, td[j]);
    Qscale += K * psi(0) * (dm - f[j]);
  }
  for (size_t j = 0; j < n; j++) { /* rings: equal f (to rounding) detach together */
    if (!isfinite(td[j])) continue;
    size_t same = 0, first = 1;
    for (size_t k = 0; k < n; k++)
      if (isfinite(td[k]) && fabs(f[k] - f[j]) <= 1e-12 * dm) {
        same++;
        if (k < j) first = 0;
      }
    ninst += first;
    if (same > largest) largest = same;
  }
  double emax = 0;
  for (int k = 0; k < NT; k++) {
    double want = 0;
    for (size_t j = 0; j < n; j++)
      if (isfinite(td[j]) && times[k] < td[j]) {
        shr_t sp = {dm, f[j], th, V, 0};
        want += K * shr_s(times[k], &sp);
      }
    emax = fmax(emax, relerr(Q[k], want, Qscale));
  }
  printf("independent pillars: n %zu touched %zu (ref %zu), instants %zu (exact %zu), largest %zu "
         "(exact %zu), t_inc %.13g (exact %.13g), t_end %.13g (exact %.13g), max dQ %.2e\n",
         n, ntouch, s.n_contact_max, s.detach_instants, ninst, s.largest_avalanche, largest, s.t_inc,
         tinc, s.t_end, tend, emax);
  CHECK(ntouch > 1 && ntouch < n); /* the case has an outer ring that never touches */
  CHECK(s.n_contact_max == ntouch && s.touch_events == ntouch);
  CHECK(s.detach_instants == ninst && s.largest_avalanche == largest && s.detach_events == ntouch);
  CHECK_CLOSE(s.t_inc, tinc, 1e-11);
  CHECK_CLOSE(s.t_end, tend, 1e-11);
  CHECK(emax < 1e-10);
  CHECK(fabs(s.Q_pulloff) < 1e-12 * Qscale); /* law none: min Q is 0, at the end */
  setae_protocol_free(&pr);
  setae_material_free(&m);
  setae_lattice_free(&L);
  free(f);
  free(C);
  free(td);
}

/* half-space compliance of a hexagonal patch: c0 from the pillar geometry, 1/(pi d) off it */
static double *halfspace_C(const setae_lattice_sites *L, double *c0) {
  const setae_fibril_array fa = {1.0, 0.4, 0.3, 2.0, 1.0, SETAE_LATTICE_HEXAGONAL, NAN};
  if (setae_compliance_c0(&fa, c0)) exit(2);
  const size_t n = setae_lattice_n(L);
  const double *x = setae_lattice_x(L), *y = setae_lattice_y(L);
  double *C = xmalloc(n * n * sizeof *C);
  for (size_t j = 0; j < n; j++)
    for (size_t k = 0; k < n; k++)
      C[j * n + k] = j == k ? *c0 : setae_compliance_halfspace(hypot(x[j] - x[k], y[j] - y[k]));
  return C;
}

/* (d) half-space, sphere, step then hold: P(t) = Psi(t) P^e, P^e the elastic (E) contact solution
 * by an active-set loop here */
static void correspondence_halfspace(void) {
  const double E = 1.0, dm = 0.08, R = 15, T = 30;
  setae_lattice_sites *L = hex_patch(3.2);
  const size_t n = setae_lattice_n(L);
  const double *x = setae_lattice_x(L), *y = setae_lattice_y(L);
  double c0;
  double *C = halfspace_C(L, &c0);
  double *f = xmalloc(n * sizeof *f), *g = xmalloc(n * sizeof *g), *Pe = xmalloc(n * sizeof *Pe);
  int *S = xmalloc(n * sizeof *S);
  for (size_t j = 0; j < n; j++) {
    f[j] = (x[j] * x[j] + y[j] * y[j]) / (2 * R);
    g[j] = E * (dm - f[j]);
    S[j] = f[j] < dm;
  }
  for (int it = 0, changed = 1; changed && it < 100; it++) {
    changed = 0;
    gauss_sub(n, C, S, g, Pe);
    for (size_t j = 0; j < n; j++) {
      double w = 0;
      for (size_t k = 0; k < n; k++) w += C[j * n + k] * Pe[k];
      if (S[j] && Pe[j] < 0) S[j] = 0, changed = 1;
      else if (!S[j] && w < g[j]) S[j] = 1, changed = 1; /* the punch would pass the free tip */
    }
  }
  size_t ns = 0;
  double Qe = 0;
  for (size_t j = 0; j < n; j++) ns += (size_t)S[j], Qe += Pe[j];
  const double tk[2] = {0, T}, vk[2] = {dm, dm};
  setae_protocol *pr = NULL;
  CHECK(setae_protocol_create_table(SETAE_CONTROL_DISPLACEMENT, 2, tk, vk, &pr) == SETAE_OK);
  setae_material *m = material();
  enum { NT = 8 };
  double times[NT] = {0, 0.01, 0.3, 1, 3, 10, 20, T};
  double *Q = xmalloc(NT * sizeof *Q), *P = xmalloc(NT * n * sizeof *P);
  setae_discrete_reference in = {n, x, y, f, c0, C, E, m, pr, SETAE_ADHESION_PC, 1e3, 0, 1e-14,
                                 NAN, NT, times};
  setae_discrete_reference_summary s;
  CHECK(setae_discrete_reference_run(&in, &s, Q, P) == SETAE_OK);
  /* CVODE's global error is some 100 rtol, and P = (W - U)/rho loses up to 1/(rho Psi(t)) more
   * late in the hold: measured against the present force Psi(t) max P^e (emax) and against the
   * force at 0+, Psi(0) max P^e (e0) */
  double emax = 0, e0 = 0, eQ = 0, Pmax = 0;
  for (size_t j = 0; j < n; j++) Pmax = fmax(Pmax, fabs(Pe[j]));
  for (int k = 0; k < NT; k++) {
    for (size_t j = 0; j < n; j++) {
      const double e = fabs(P[k * n + j] - psi(times[k]) * Pe[j]);
      emax = fmax(emax, e / (psi(times[k]) * Pmax));
      e0 = fmax(e0, e / (psi(0) * Pmax));
    }
    eQ = fmax(eQ, relerr(Q[k], psi(times[k]) * Qe, psi(times[k]) * Qe));
  }
  printf("correspondence (half-space, n %zu, contact %zu, ref %zu, rtol 1e-14): max |P - Psi P^e| ="
         " %.2e of Psi(t) max P^e, %.2e of Psi(0) max P^e; Q %.2e; steps %ld\n", n, ns,
         s.n_contact_max, emax, e0, eQ, s.steps);
  CHECK(e0 < 1e-10);
  CHECK(emax < 2e-9 && eQ < 2e-9);
  CHECK(ns > 3 && ns < n);
  CHECK(s.n_contact_max == ns && s.detach_events == 0);
  setae_protocol_free(&pr);
  setae_material_free(&m);
  setae_lattice_free(&L);
  free(C);
  free(f);
  free(g);
  free(Pe);
  free(S);
  free(Q);
  free(P);
}

/* (e) pc avalanche: a flat punch over a hexagonal patch on a half-space, all pillars attached. With
 * the set fixed, P_j(t) = E z_j s(t), z = C^{-1} 1, s(t) = Psi(t) dm - V int_0^(t - th) Psi, and the
 * hereditary part U = W - rho P = E z (delta0 - rho s); at the first P_j = -P_c the avalanche is
 * replayed here with that U held */
static void avalanche(double radius) {
  const double E = 1.0, dm = 0.05, th = 3, V = 0.05;
  setae_lattice_sites *L = hex_patch(radius);
  const size_t n = setae_lattice_n(L);
  const double *x = setae_lattice_x(L), *y = setae_lattice_y(L);
  double c0;
  double *C = halfspace_C(L, &c0);
  double *f = xmalloc(n * sizeof *f), *one = xmalloc(n * sizeof *one), *z = xmalloc(n * sizeof *z);
  for (size_t j = 0; j < n; j++) f[j] = 0, one[j] = 1;
  gauss(n, C, one, z);
  double zmax = 0, zsum = 0;
  for (size_t j = 0; j < n; j++) zmax = fmax(zmax, z[j]), zsum += z[j];
  const double Pc = 0.3 * E * zmax * dm; /* 0.3 of the largest relaxed force at the hold */
  shr_t sp = {dm, 0, th, V, 0};
  const double t_inc = shr_root(sp, Pc / (E * zmax));
  /* the avalanche, replayed */
  const double rho = 1 / psi(0), s_inc = shr_s(t_inc, &sp);
  const double d0 = dm - V * (t_inc - th);
  double *U = xmalloc(n * sizeof *U), *b = xmalloc(n * sizeof *b), *Wn = xmalloc(n * sizeof *Wn);
  int *att = xmalloc(n * sizeof *att);
  for (size_t j = 0; j < n; j++) U[j] = E * z[j] * (d0 - rho * s_inc), att[j] = 1;
  size_t rounds = 0, gone = 0;
  for (int changed = 1; changed;) {
    changed = 0;
    for (size_t j = 0; j < n; j++) {
      b[j] = E * d0;
      for (size_t k = 0; k < n; k++)
        if (!att[k]) b[j] -= C[j * n + k] * U[k];
    }
    gauss_sub(n, C, att, b, Wn);
    for (size_t j = 0; j < n; j++)
      if (att[j] && (Wn[j] - U[j]) / rho <= -Pc * (1 - 1e-9)) att[j] = 0, gone++, changed = 1;
    rounds += (size_t)changed;
  }
  setae_material *m = material();
  setae_protocol *pr = shr(dm, th, V);
  setae_discrete_reference in = {n, x, y, f, c0, C, E, m, pr, SETAE_ADHESION_PC, Pc, 0, 1e-12, NAN,
                                 0, NULL};
  setae_discrete_reference_summary s;
  CHECK(setae_discrete_reference_run(&in, &s, NULL, NULL) == SETAE_OK);
  const double Qinc = -E * zsum * Pc / (E * zmax);
  printf("avalanche (flat punch, n %zu): replayed here: %zu rounds, %zu pillars; reference: %zu "
         "instants, largest %zu, t_inc %.15g (exact %.15g, rel %.2e), t_end %.15g, Q_pulloff %.12g "
         "(exact %.12g)\n", n, rounds, gone, s.detach_instants, s.largest_avalanche, s.t_inc, t_inc,
         fabs(s.t_inc - t_inc) / t_inc, s.t_end, s.Q_pulloff, Qinc);
  CHECK(gone == n && rounds >= 2); /* the case is an avalanche: the outer ring overloads the rest */
  CHECK(s.detach_instants == 1 && s.largest_avalanche == n && s.detach_events == n);
  CHECK(s.n_contact_max == n);
  CHECK_CLOSE(s.t_inc, t_inc, 1e-11);
  CHECK(s.t_end == s.t_inc);
  CHECK(s.pulloff_at_event == 1);
  CHECK(relerr(s.Q_pulloff, Qinc, fabs(Qinc)) < 1e-9);
  CHECK(relerr(s.Q_inc, Qinc, fabs(Qinc)) < 1e-9);
  setae_protocol_free(&pr);
  setae_material_free(&m);
  setae_lattice_free(&L);
  free(C);
  free(f);
  free(one);
  free(z);
  free(U);
  free(b);
  free(Wn);
  free(att);
}

/* bad input is refused */
static void refusals(void) {
  setae_material *m = material();
  setae_protocol *pr = shr(0.1, 1, 0.1), *pf = NULL;
  CHECK(setae_protocol_create_step_hold_retract(SETAE_CONTROL_FORCE, 1, 1, 0.1, &pf) == SETAE_OK);
  double f[2] = {0, 0}, C[4] = {1, 0.1, 0.1, 1}, Cbad[4] = {1, 0.1, 0.2, 1}, tb[2] = {2, 1};
  setae_discrete_reference ok = {2, NULL, NULL, f, 1, C, 1, m, pr, SETAE_ADHESION_NONE, 0, 0, 0,
                                 NAN, 0, NULL};
  setae_discrete_reference_summary s;
  CHECK(setae_discrete_reference_run(&ok, &s, NULL, NULL) == SETAE_OK);
  CHECK(setae_discrete_reference_run(NULL, &s, NULL, NULL) == SETAE_ERR_INVALID);
  CHECK(setae_discrete_reference_run(&ok, NULL, NULL, NULL) == SETAE_ERR_INVALID);
  setae_discrete_reference bad = ok;
  bad.C = Cbad;
  CHECK(setae_discrete_reference_run(&bad, &s, NULL, NULL) == SETAE_ERR_INVALID);
  bad = ok, bad.protocol = pf;
  CHECK(setae_discrete_reference_run(&bad, &s, NULL, NULL) == SETAE_ERR_INVALID);
  bad = ok, bad.law = SETAE_ADHESION_PC;
  CHECK(setae_discrete_reference_run(&bad, &s, NULL, NULL) == SETAE_ERR_INVALID);
  bad = ok, bad.law = SETAE_ADHESION_SLP, bad.dl_max = -1;
  CHECK(setae_discrete_reference_run(&bad, &s, NULL, NULL) == SETAE_ERR_INVALID);
  bad = ok, bad.n_times = 2, bad.times = tb;
  CHECK(setae_discrete_reference_run(&bad, &s, NULL, NULL) == SETAE_ERR_INVALID);
  bad = ok, bad.rtol = 1e-3;
  CHECK(setae_discrete_reference_run(&bad, &s, NULL, NULL) == SETAE_ERR_INVALID);
  f[1] = -1;
  CHECK(setae_discrete_reference_run(&ok, &s, NULL, NULL) == SETAE_ERR_INVALID);
  f[1] = 0;
  C[1] = C[2] = 2; /* C_SS not positive definite once both pillars touch */
  CHECK(setae_discrete_reference_run(&ok, &s, NULL, NULL) == SETAE_ERR_SOLVER);
  setae_protocol_free(&pf);
  setae_protocol_free(&pr);
  setae_material_free(&m);
}

int main(void) {
  one_pillar(SETAE_ADHESION_SLP, 0.01);
  one_pillar(SETAE_ADHESION_SLP, 0.0); /* a flat punch */
  one_pillar(SETAE_ADHESION_PC, 0.01);
  one_pillar_schapery();
  independent_pillars();
  correspondence_halfspace();
  avalanche(1.0);
  avalanche(2.0);
  refusals();
  CHECK_DONE();
}
