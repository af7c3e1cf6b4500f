/* test_material.c: Prony materials vs closed forms, the creep/relaxation convolution identity
 * (closed-form termwise and GSL quadrature), interlacing, input validation and ownership. */
#include "check.h"
#include "setae/error.h"
#include "setae/material.h"

#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#define NELEM(a) (sizeof(a) / sizeof((a)[0]))

/* ---- reference evaluators built from the term arrays only ---------------------------------- */

typedef struct {
  size_t n;
  const double *g, *tau, *h, *theta;
} spectrum;

/* Term arrays of m. */
static spectrum spectrum_of(const setae_material *m) {
  spectrum s = {setae_material_nterms(m), setae_material_g(m), setae_material_tau(m),
                setae_material_h(m), setae_material_theta(m)};
  return s;
}

/* Psi(t) from the arrays. */
static double ref_psi(const spectrum *s, double t) {
  double v = 1.0;
  for (size_t i = 0; i < s->n; i++)
    v += s->g[i] * exp(-t / s->tau[i]);
  return v;
}

/* Phi'(t) from the arrays. */
static double ref_phidot(const spectrum *s, double t) {
  double v = 0.0;
  for (size_t k = 0; k < s->n; k++)
    v += s->h[k] / s->theta[k] * exp(-t / s->theta[k]);
  return v;
}

/* rho = 1/(1 + sum g) from the user's input (before any dropping/merging). */
static double ref_rho(size_t n, const double *g) {
  double s = 0.0;
  for (size_t i = 0; i < n; i++)
    s += g[i];
  return 1.0 / (1.0 + s);
}

/* Psi(t) Phi(0) + int_0^t Psi(t-s) Phi'(s) ds - 1, in closed form termwise, with
 * Phi(0) = rho0. int_0^t exp(-(t-s)/tau) (h/theta) exp(-s/theta) ds with
 * D = 1/tau - 1/theta = (theta - tau)/(tau theta) is written so no exponential grows. */
static double identity_closed(const spectrum *s, double rho0, double t) {
  double v = ref_psi(s, t) * rho0 - 1.0;
  for (size_t k = 0; k < s->n; k++) {
    const double th = s->theta[k], a = s->h[k] / th;
    v += -s->h[k] * expm1(-t / th); /* the "1" of Psi */
    for (size_t i = 0; i < s->n; i++) {
      const double ta = s->tau[i];
      const double D = (th - ta) / (ta * th);
      double I;
      if (D == 0.0) /* theta == tau in double: only when a root is within 1 ulp of a pole */
        I = a * t * exp(-t / th);
      else if (D > 0.0)
        I = a * exp(-t / th) * (-expm1(-t * D)) / D;
      else
        I = a * exp(-t / ta) * expm1(t * D) / D;
      v += s->g[i] * I;
    }
  }
  return v;
}

typedef struct {
  const spectrum *s;
  double t;
  int from_end; /* integrate in u = t - s */
} quad_params;

static double quad_integrand(double x, void *p) {
  const quad_params *q = p;
  if (q->from_end) /* x = u = t - s */
    return ref_psi(q->s, x) * ref_phidot(q->s, q->t - x);
  return ref_psi(q->s, q->t - x) * ref_phidot(q->s, x);
}

/* Same residual as identity_closed, with the integral by gsl_integration_qag on log-spaced
 * subintervals refined towards both s = 0 and s = t (where Phi' and Psi(t - .) vary fastest).
 * tmin is the smallest time scale of the spectrum. */
static double identity_quad(const spectrum *s, double rho0, double t, double tmin,
                            gsl_integration_workspace *w) {
  double v = ref_psi(s, t) * rho0 - 1.0;
  if (t == 0.0)
    return v;
  for (int end = 0; end < 2; end++) {
    quad_params qp = {s, t, end};
    gsl_function F = {quad_integrand, &qp};
    double hi = 0.5 * t;
    for (;;) {
      double lo = hi / sqrt(10.0);
      if (lo < 1e-4 * tmin)
        lo = 0.0;
      double r, err;
      (void)gsl_integration_qag(&F, lo, hi, 1e-18, 1e-14, 1000, GSL_INTEG_GAUSS61, w, &r, &err);
      v += r;
      if (lo == 0.0)
        break;
      hi = lo;
    }
  }
  return v;
}

/* ---- 1. standard solid closed forms --------------------------------------------------------- */

static void test_standard_solid(void) {
  const double rhos[] = {1e-3, 0.1, 0.5, 0.999};
  const double taus[] = {1e-3, 1.0, 37.5, 1e3};
  for (size_t a = 0; a < NELEM(rhos); a++) {
    for (size_t b = 0; b < NELEM(taus); b++) {
      const double rho = rhos[a], tau = taus[b], gg = (1.0 - rho) / rho;
      setae_material *m = NULL;
      CHECK(setae_material_create_standard_solid(rho, tau, &m) == SETAE_OK);
      if (!m)
        continue;
      CHECK(setae_material_nterms(m) == 1);
      CHECK_CLOSE(setae_material_rho(m), rho, 1e-15);
      CHECK_CLOSE(setae_material_g(m)[0], gg, 1e-15);
      CHECK_CLOSE(setae_material_tau(m)[0], tau, 0.0);
      CHECK_CLOSE(setae_material_theta(m)[0], tau / rho, 1e-14);
      CHECK_CLOSE(setae_material_h(m)[0], 1.0 - rho, 1e-14);
      const double tf[] = {0.0, 1e-6, 1e-3, 0.1, 0.5, 1.0, 2.0, 10.0, 100.0, 1e4};
      for (size_t k = 0; k < NELEM(tf); k++) {
        const double t = tf[k] * tau / rho; /* spans the creep time scale */
        const double x = rho * t / tau;
        CHECK_CLOSE(setae_material_relaxation(m, t), 1.0 + gg * exp(-t / tau), 1e-14);
        CHECK_CLOSE(setae_material_relaxation_integral(m, t), t - gg * tau * expm1(-t / tau),
                    1e-14);
        /* Phi = 1 - (1-rho) e^{-x} = rho - (1-rho) expm1(-x) */
        CHECK_CLOSE(setae_material_creep(m, t), rho - (1.0 - rho) * expm1(-x), 1e-14);
        /* a pure exponential: argument rounding is amplified by x */
        CHECK_CLOSE(setae_material_creep_rate(m, t), (1.0 - rho) * rho / tau * exp(-x),
                    1e-14 * (1.0 + x));
      }
      setae_material_free(&m);
      CHECK(m == NULL);
    }
  }
}

/* ---- 1b. two-term spectrum vs the quadratic formula ----------------------------------------- */

/* With s = -lambda, f = 0 is A lambda^2 - B lambda + 1 = 0, A = tau1 tau2 (1+g1+g2),
 * B = tau1 (1+g1) + tau2 (1+g2). s Phi^ = P/Q with P = (1+s tau1)(1+s tau2),
 * Q = 1 + B s + A s^2, so h_k = P(-lambda_k) / (lambda_k Q'(-lambda_k)). */
static void test_two_term(void) {
  const double g[] = {0.7, 2.5}, tau[] = {3.0, 0.02};
  setae_material *m = NULL;
  CHECK(setae_material_create_prony(2, g, tau, &m) == SETAE_OK);
  if (!m)
    return;
  const double A = tau[0] * tau[1] * (1.0 + g[0] + g[1]);
  const double B = tau[0] * (1.0 + g[0]) + tau[1] * (1.0 + g[1]);
  const double sq = sqrt(B * B - 4.0 * A);
  const double lam[2] = {2.0 / (B + sq), (B + sq) / (2.0 * A)}; /* small root first */
  for (int k = 0; k < 2; k++) {
    const double s = -lam[k];
    const double P = (1.0 + s * tau[0]) * (1.0 + s * tau[1]);
    const double dQ = B + 2.0 * A * s;
    CHECK_CLOSE(setae_material_theta(m)[k], 1.0 / lam[k], 1e-14);
    CHECK_CLOSE(setae_material_h(m)[k], P / (lam[k] * dQ), 1e-13);
  }
  setae_material_free(&m);
}

/* ---- 2./3./4. limits, identity, interlacing on a spectrum ----------------------------------- */

/* Interlacing (strict unless a root is closer to its pole than 1 ulp), h > 0, sum h, limits. */
static void check_structure(const setae_material *m, double rho0, int strict) {
  const spectrum s = spectrum_of(m);
  double hsum = 0.0;
  for (size_t k = 0; k < s.n; k++) {
    CHECK(strict ? s.h[k] > 0.0 : s.h[k] >= 0.0); /* h may underflow for g ~ 1e-300 */
    CHECK(strict ? s.theta[k] > s.tau[k] : s.theta[k] >= s.tau[k]);
    if (k + 1 < s.n)
      CHECK(strict ? s.tau[k] > s.theta[k + 1] : s.tau[k] >= s.theta[k + 1]);
    hsum += s.h[k];
  }
  CHECK_CLOSE(hsum, 1.0 - rho0, 1e-14);
  CHECK_CLOSE(setae_material_rho(m), rho0, 1e-15);
  CHECK_CLOSE(setae_material_creep(m, 0.0), rho0, 1e-15);
  CHECK_CLOSE(setae_material_relaxation(m, 0.0), 1.0 / rho0, 1e-15);
  CHECK_CLOSE(setae_material_relaxation(m, 0.0) * setae_material_creep(m, 0.0), 1.0, 1e-14);
  if (s.n > 0) {
    const double tbig = 1e3 * s.theta[0];
    CHECK_CLOSE(setae_material_creep(m, tbig), 1.0, 1e-15);
    CHECK_CLOSE(setae_material_relaxation(m, tbig), 1.0, 1e-15);
  }
}

/* Builds the spectrum, checks structure and the convolution identity at t = 0 and t over all
 * decades, closed form always and quadrature if use_quad; prints the worst residuals. */
static void test_spectrum(const char *name, size_t n, const double *g, const double *tau,
                          int use_quad, int strict) {
  setae_material *m = NULL;
  int st = setae_material_create_prony(n, g, tau, &m);
  CHECK(st == SETAE_OK);
  if (!m) {
    fprintf(stderr, "%s: create failed (%s)\n", name, setae_strerror(st));
    return;
  }
  const double rho0 = ref_rho(n, g);
  check_structure(m, rho0, strict);
  const spectrum s = spectrum_of(m);
  const double tmin = s.tau[s.n - 1], tmax = s.theta[0]; /* tau_n < theta_n */
  /* the material's own evaluators agree with the reference ones */
  for (double t = 1e-3 * tmin; t < 1e3 * tmax; t *= 7.3) {
    CHECK_CLOSE(setae_material_relaxation(m, t), ref_psi(&s, t), 1e-14);
    CHECK_CLOSE(setae_material_creep_rate(m, t), ref_phidot(&s, t), 1e-14);
  }
  gsl_integration_workspace *w = use_quad ? gsl_integration_workspace_alloc(1000) : NULL;
  double worst_c = 0.0, worst_q = 0.0, t_c = 0.0, t_q = 0.0;
  const int k0 = (int)floor(4.0 * log10(tmin)) - 12, k1 = (int)ceil(4.0 * log10(tmax)) + 12;
  for (int k = k0 - 1; k <= k1; k++) {
    const double t = (k < k0) ? 0.0 : pow(10.0, 0.25 * k);
    const double ec = fabs(identity_closed(&s, rho0, t));
    CHECK(ec <= 1e-12);
    if (ec > worst_c) {
      worst_c = ec;
      t_c = t;
    }
    if (w) {
      const double eq = fabs(identity_quad(&s, rho0, t, tmin, w));
      CHECK(eq <= 1e-11);
      if (eq > worst_q) {
        worst_q = eq;
        t_q = t;
      }
    }
  }
  printf("%-22s n=%2zu rho=%.4g  identity worst |res|: closed %.2e (t=%.3g)", name, s.n, rho0,
         worst_c, t_c);
  if (w)
    printf(", quadrature %.2e (t=%.3g)", worst_q, t_q);
  printf("\n");
  if (w)
    gsl_integration_workspace_free(w);
  setae_material_free(&m);
}

static void test_spectra(void) {
  {
    const double g[] = {1.0, 0.5, 2.0}, tau[] = {0.1, 10.0, 1.0};
    test_spectrum("3-term", NELEM(g), g, tau, 1, 1);
  }
  {
    double g[11], tau[11];
    for (int i = 0; i < 11; i++) {
      tau[i] = 2e-2 * pow(10.0, i);
      g[i] = 0.5 * pow(0.02, i / 10.0); /* 0.5 .. 0.01 */
    }
    test_spectrum("PMMA-like 11-term", 11, g, tau, 1, 1);
  }
  {
    const double g[13] = {0.05, 0.1, 0.2, 0.4, 0.8, 1.0, 1.2, 1.0, 0.8, 0.4, 0.2, 0.1, 0.05};
    double tau[13];
    for (int i = 0; i < 13; i++)
      tau[i] = 1e-6 * pow(10.0, 13.0 * i / 12.0); /* 1e-6 .. 1e7 */
    test_spectrum("13-term 13 decades", 13, g, tau, 1, 1);
  }
  {
    /* tiny terms on both sides of their poles: near tau = 1 the zero lies to the right */
    const double g[] = {0.3, 1e-12, 0.2, 1e-12, 0.5, 1e-12};
    const double tau[] = {1e3, 1e2, 10.0, 1.0, 0.9, 1e-2};
    test_spectrum("g=1e-12 terms", NELEM(g), g, tau, 1, 1);
  }
  {
    const double g[] = {0.3, 0.4, 0.2}, tau[] = {1.0, 1.0000001, 10.0};
    test_spectrum("tau 1, 1.0000001", NELEM(g), g, tau, 1, 1);
  }
  {
    const double g[] = {0.3, 0.4, 0.2, 1e-12}, tau[] = {1.0, 1.0 + 1e-12, 1e-3, 1.0 - 1e-12};
    test_spectrum("tau 1 +- 1e-12", NELEM(g), g, tau, 0, 0);
  }
  {
    /* zero within less than DBL_MIN (relative) of the pole at 1: theta == tau, h underflows */
    const double g[] = {1e-300, 1.0, 0.5}, tau[] = {1.0, 1.0 + 1e-10, 10.0};
    test_spectrum("g=1e-300 at 1+-1e-10", NELEM(g), g, tau, 0, 0);
  }
  {
    const double g[] = {999.0, 1e3, 5e2}, tau[] = {1.0, 1e-2, 1e-5};
    test_spectrum("rho ~ 4e-4", NELEM(g), g, tau, 1, 1);
  }
}

/* ---- 4b. tiny weights vs 80-digit reference values ------------------------------------------ */

/* theta_k, h_k computed independently with mpmath (80 digits, bisection on f(lambda) between
 * poles, h = 1/(lambda f'), from the exact binary values of the inputs). The convolution
 * identity cannot see errors in h ~ 1e-13 at 1e-12, so these pin the tiny terms down. */
static void test_reference_values(void) {
  static const double g1[] = {0.3, 1e-12, 0.2, 1e-12, 0.5, 1e-12};
  static const double t1[] = {1e3, 1e2, 10.0, 1.0, 0.9, 1e-2};
  static const double r1[][2] = {
      {1300.569863865198286, 0.231443018484024689759},
      {100.00000000007653626, 5.85779911241043538597e-13},
      {11.5855356071547961788, 0.107917779999339392341},
      {1.1946005276717114681, 0.160639201516438788531},
      {0.999999999999664145234, 1.12798423512027840339e-13},
      {0.0100000000000049856975, 2.48551034637783878162e-13},
  };
  static const double g2[] = {0.3, 0.4, 0.2, 1e-12};
  static const double t2[] = {1.0, 1.0 + 1e-12, 1e-3, 1.0 - 1e-12};
  static const double r2[][2] = {
      {1.70008240711821081887, 0.411821721107176542966},
      {1.00000000000042860953, 3.49916434658854280096e-25},
      {0.999999999999000022122, 4.00000065596820689227e-36},
      {0.00111759288376070719648, 0.0618624894194162609688},
  };
  /* f without the tiny pole vanishes exactly at 1/tau = 0.1, so the two zeros straddling it
   * are ill-conditioned in the rounding of the other terms: double-only evaluation gives h
   * errors ~1e-13 here; the library evaluates in long double where that is wider. */
  static const double g3[] = {0.5, 1e-6, 14.0};
  static const double t3[] = {100.0, 10.0, 1.0};
  static const double r3[][2] = {
      {155.000004028537632019, 0.376863215031018227792},
      {10.0074770794105601802, 0.279436305381338206876},
      {9.99252889205180780079, 0.279184354717716137585},
  };
  const double tol3 = (LDBL_MANT_DIG > DBL_MANT_DIG) ? 1e-14 : 3e-13;
  const struct {
    size_t n;
    const double *g, *tau;
    const double (*ref)[2];
    double htol;
  } cases[] = {{NELEM(g1), g1, t1, r1, 1e-14}, {NELEM(g2), g2, t2, r2, 1e-14},
               {NELEM(g3), g3, t3, r3, tol3}};
  for (size_t c = 0; c < NELEM(cases); c++) {
    setae_material *m = NULL;
    CHECK(setae_material_create_prony(cases[c].n, cases[c].g, cases[c].tau, &m) == SETAE_OK);
    if (!m)
      continue;
    CHECK(setae_material_nterms(m) == cases[c].n);
    double worst_t = 0.0, worst_h = 0.0;
    for (size_t k = 0; k < cases[c].n && k < setae_material_nterms(m); k++) {
      const double th = setae_material_theta(m)[k], h = setae_material_h(m)[k];
      CHECK_CLOSE(th, cases[c].ref[k][0], 1e-15);
      CHECK_CLOSE(h, cases[c].ref[k][1], cases[c].htol);
      worst_t = fmax(worst_t, fabs(th - cases[c].ref[k][0]) / cases[c].ref[k][0]);
      worst_h = fmax(worst_h, fabs(h - cases[c].ref[k][1]) / cases[c].ref[k][1]);
    }
    printf("reference case %zu: worst rel err theta %.2e, h %.2e\n", c + 1, worst_t, worst_h);
    setae_material_free(&m);
  }
}

/* ---- 5. bad inputs -------------------------------------------------------------------------- */

static void expect_invalid(size_t n, const double *g, const double *tau) {
  setae_material *m = (setae_material *)&m; /* non-NULL garbage must be overwritten */
  CHECK(setae_material_create_prony(n, g, tau, &m) == SETAE_ERR_INVALID);
  CHECK(m == NULL);
}

static void test_bad_inputs(void) {
  const double ok_g[] = {0.5, 0.2}, ok_tau[] = {1.0, 2.0};
  const double neg_g[] = {0.5, -1e-300}, zero_tau[] = {1.0, 0.0}, neg_tau[] = {-1.0, 2.0};
  const double nan_g[] = {NAN, 0.2}, nan_tau[] = {1.0, NAN};
  const double inf_g[] = {0.5, INFINITY}, inf_tau[] = {INFINITY, 2.0};
  const double huge_g[] = {DBL_MAX, DBL_MAX};
  expect_invalid(2, neg_g, ok_tau);
  expect_invalid(2, ok_g, zero_tau);
  expect_invalid(2, ok_g, neg_tau);
  expect_invalid(2, nan_g, ok_tau);
  expect_invalid(2, ok_g, nan_tau);
  expect_invalid(2, inf_g, ok_tau);
  expect_invalid(2, ok_g, inf_tau);
  expect_invalid(2, huge_g, ok_tau); /* 1 + sum g overflows */
  expect_invalid(2, NULL, ok_tau);
  expect_invalid(2, ok_g, NULL);
  CHECK(setae_material_create_prony(2, ok_g, ok_tau, NULL) == SETAE_ERR_INVALID);

  const double bad_rho[] = {0.0, 1.0, -0.5, 1.5, NAN, INFINITY};
  for (size_t i = 0; i < NELEM(bad_rho); i++) {
    setae_material *m = (setae_material *)&m;
    CHECK(setae_material_create_standard_solid(bad_rho[i], 1.0, &m) == SETAE_ERR_INVALID);
    CHECK(m == NULL);
  }
  const double bad_tau[] = {0.0, -1.0, NAN, INFINITY};
  for (size_t i = 0; i < NELEM(bad_tau); i++) {
    setae_material *m = (setae_material *)&m;
    CHECK(setae_material_create_standard_solid(0.5, bad_tau[i], &m) == SETAE_ERR_INVALID);
    CHECK(m == NULL);
  }
  CHECK(setae_material_create_standard_solid(0.5, 1.0, NULL) == SETAE_ERR_INVALID);
}

/* ---- 6. merging, dropping, elastic case, clone, free ---------------------------------------- */

static void test_merge_drop_clone(void) {
  const double g[] = {0.2, 0.0, 0.3, 0.1, 0.0}, tau[] = {1.0, 5.0, 1.0, 10.0, 1e-3};
  setae_material *m = NULL;
  CHECK(setae_material_create_prony(NELEM(g), g, tau, &m) == SETAE_OK);
  if (!m)
    return;
  CHECK(setae_material_nterms(m) == 2);
  CHECK(setae_material_tau(m)[0] == 10.0 && setae_material_tau(m)[1] == 1.0);
  CHECK_CLOSE(setae_material_g(m)[0], 0.1, 0.0);
  CHECK_CLOSE(setae_material_g(m)[1], 0.5, 1e-16);
  CHECK_CLOSE(setae_material_rho(m), 1.0 / 1.6, 1e-15);

  /* same as the merged spectrum given directly, in the other order */
  const double g2[] = {0.5, 0.1}, tau2[] = {1.0, 10.0};
  setae_material *m2 = NULL;
  CHECK(setae_material_create_prony(2, g2, tau2, &m2) == SETAE_OK);
  if (m2) {
    for (size_t k = 0; k < 2; k++) {
      CHECK_CLOSE(setae_material_theta(m)[k], setae_material_theta(m2)[k], 1e-15);
      CHECK_CLOSE(setae_material_h(m)[k], setae_material_h(m2)[k], 1e-15);
    }
    setae_material_free(&m2);
  }

  setae_material *c = setae_material_clone(m);
  CHECK(c != NULL);
  if (c) {
    CHECK(c != m);
    CHECK(setae_material_nterms(c) == setae_material_nterms(m));
    CHECK(setae_material_g(c) != setae_material_g(m));
    CHECK(setae_material_rho(c) == setae_material_rho(m));
    double want[4][2];
    for (size_t k = 0; k < 2; k++) {
      CHECK(setae_material_g(c)[k] == setae_material_g(m)[k]);
      CHECK(setae_material_tau(c)[k] == setae_material_tau(m)[k]);
      CHECK(setae_material_h(c)[k] == setae_material_h(m)[k]);
      CHECK(setae_material_theta(c)[k] == setae_material_theta(m)[k]);
      want[0][k] = setae_material_g(m)[k];
      want[1][k] = setae_material_tau(m)[k];
      want[2][k] = setae_material_h(m)[k];
      want[3][k] = setae_material_theta(m)[k];
    }
    const double t = 3.3;
    const double phi = setae_material_creep(m, t);
    setae_material_free(&m); /* the clone must survive its original */
    CHECK(m == NULL);
    for (size_t k = 0; k < 2; k++) {
      CHECK(setae_material_g(c)[k] == want[0][k]);
      CHECK(setae_material_tau(c)[k] == want[1][k]);
      CHECK(setae_material_h(c)[k] == want[2][k]);
      CHECK(setae_material_theta(c)[k] == want[3][k]);
    }
    CHECK(setae_material_creep(c, t) == phi);
    setae_material_free(&c);
  }
  setae_material_free(&m);

  /* all terms dropped: purely elastic */
  const double gz[] = {0.0, 0.0};
  setae_material *e = NULL;
  CHECK(setae_material_create_prony(2, gz, tau, &e) == SETAE_OK);
  if (e) {
    CHECK(setae_material_nterms(e) == 0);
    CHECK(setae_material_rho(e) == 1.0);
    CHECK(setae_material_relaxation(e, 2.0) == 1.0);
    CHECK(setae_material_creep(e, 0.0) == 1.0);
    CHECK(setae_material_creep(e, 2.0) == 1.0);
    CHECK(setae_material_creep_rate(e, 2.0) == 0.0);
    CHECK(setae_material_relaxation_integral(e, 2.5) == 2.5);
    setae_material *ec = setae_material_clone(e);
    CHECK(ec != NULL && setae_material_nterms(ec) == 0);
    setae_material_free(&ec);
    setae_material_free(&e);
  }
  setae_material *e0 = NULL;
  CHECK(setae_material_create_prony(0, NULL, NULL, &e0) == SETAE_OK);
  CHECK(e0 != NULL && setae_material_nterms(e0) == 0);
  setae_material_free(&e0);

  setae_material *null_m = NULL;
  setae_material_free(&null_m);
  CHECK(null_m == NULL);
  setae_material_free(NULL);
  CHECK(setae_material_clone(NULL) == NULL);
}

int main(void) {
  gsl_set_error_handler_off(); /* qag may report roundoff limits; the residual is checked */
  test_standard_solid();
  test_two_term();
  test_spectra();
  test_reference_values();
  test_bad_inputs();
  test_merge_drop_clone();
  CHECK_DONE();
}
