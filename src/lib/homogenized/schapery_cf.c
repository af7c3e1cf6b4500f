/* schapery_cf.c: Schapery's memory integral in closed form on one linear unloading ramp (the
 * mathematics only; the model's side, which builds p0 and d_i from the loading history, is in
 * model_cf.c).
 *
 * On that piece (x = u - t_m, rate r = delta0' < 0) every internal variable is known exactly,
 *   X_i(u) = e^{-x/tau_i} X_i(t_m) + tau_i r (1 - e^{-x/tau_i}),
 * so the pressure of the point v = r^2 that entered the contact during loading is
 *   p(v,u)/k_inf = p0(v) + r x - sum_i d_i(v) (1 - e^{-x/tau_i}),
 *   p0 = p(v, t_m),   d_i = a_i - g_i E_i(v, t_m),   a_i = g_i (X_i(t_m) - tau_i r),
 * and the force moments are M_i = g_i [s X_i(t) - e^{-x/tau_i} F_i(s)] (F_i below).
 * Schapery's functional integrates p^2 against the creep-rate kernel
 * sum_k (h_k/theta_k) e^{-(t-u)/theta_k} over [t0(v), t] in closed form: with s = (u - t0)/X on
 * the window X = t - t0, the terms slow on the window (X/tau_i <= 1) whose weight is large next
 * to p enter a polynomial in s by their Taylor series and the others stay exponentials, so that p^2 is a polynomial, the
 * polynomial times one exponential, and products of two exponentials, each integrated by
 *   W_m(alpha, mu) = int_0^X e^{-alpha (X - z)} e^{-mu z} (z/X)^m dz
 * from the recurrences that are stable for it (IK below). The split keeps the large weights
 * d_i of slow terms under fast unloading (tau_i |r| >> delta) from cancelling: summed as plain
 * exponentials they lose (d_i / p)^2 of the 16 digits. t0(v), where the point turns tensile, is
 * the root of the closed-form p (safeguarded Newton). Cost: O(n (M + n_f M + n_f^2)) per
 * evaluation, M <= 24 the degree and n_f the fast terms, with no state or stored step. */
#include "homogenized/schapery_cf.h"

#include <math.h>

/* The integrals int_0^1 e^{-c (1 - s)} s^m ds = I_m(c) (for c >= -2) or, for c < -2,
 * int_0^1 e^{c s} s^m ds = K_m(-c), for m = 0..mmax, each by the recurrence that is stable for it:
 *   I_m = (1 - m I_{m-1}) / c  upward while m < c,   I_{m-1} = (1 - c I_m) / m  downward,
 *   K_m = (m K_{m-1} - e^{-c'}) / c'  upward while m < c',  K_{m-1} = (c' K_m + e^{-c'}) / m down,
 * started from I_0 = -expm1(-c)/c, K_0 = -expm1(-c')/c', and from the top by the series
 *   I_m(c) = m! sum_j (-c)^j / (j + m + 1)!   (|c| < m + 2: its terms shrink from the first),
 *   K_m(c') = e^{-c'} I_m(-c')                (positive terms). */
/* 1/k, k < 256 (the series and recurrences below divide by small integers only) */
static const double RCP[256] = {0,
  1.0/1, 1.0/2, 1.0/3, 1.0/4, 1.0/5, 1.0/6, 1.0/7, 1.0/8, 1.0/9, 1.0/10, 1.0/11, 1.0/12,
  1.0/13, 1.0/14, 1.0/15, 1.0/16, 1.0/17, 1.0/18, 1.0/19, 1.0/20, 1.0/21, 1.0/22, 1.0/23, 1.0/24,
  1.0/25, 1.0/26, 1.0/27, 1.0/28, 1.0/29, 1.0/30, 1.0/31, 1.0/32, 1.0/33, 1.0/34, 1.0/35, 1.0/36,
  1.0/37, 1.0/38, 1.0/39, 1.0/40, 1.0/41, 1.0/42, 1.0/43, 1.0/44, 1.0/45, 1.0/46, 1.0/47, 1.0/48,
  1.0/49, 1.0/50, 1.0/51, 1.0/52, 1.0/53, 1.0/54, 1.0/55, 1.0/56, 1.0/57, 1.0/58, 1.0/59, 1.0/60,
  1.0/61, 1.0/62, 1.0/63, 1.0/64, 1.0/65, 1.0/66, 1.0/67, 1.0/68, 1.0/69, 1.0/70, 1.0/71, 1.0/72,
  1.0/73, 1.0/74, 1.0/75, 1.0/76, 1.0/77, 1.0/78, 1.0/79, 1.0/80, 1.0/81, 1.0/82, 1.0/83, 1.0/84,
  1.0/85, 1.0/86, 1.0/87, 1.0/88, 1.0/89, 1.0/90, 1.0/91, 1.0/92, 1.0/93, 1.0/94, 1.0/95, 1.0/96,
  1.0/97, 1.0/98, 1.0/99, 1.0/100, 1.0/101, 1.0/102, 1.0/103, 1.0/104, 1.0/105, 1.0/106, 1.0/107, 1.0/108,
  1.0/109, 1.0/110, 1.0/111, 1.0/112, 1.0/113, 1.0/114, 1.0/115, 1.0/116, 1.0/117, 1.0/118, 1.0/119, 1.0/120,
  1.0/121, 1.0/122, 1.0/123, 1.0/124, 1.0/125, 1.0/126, 1.0/127, 1.0/128, 1.0/129, 1.0/130, 1.0/131, 1.0/132,
  1.0/133, 1.0/134, 1.0/135, 1.0/136, 1.0/137, 1.0/138, 1.0/139, 1.0/140, 1.0/141, 1.0/142, 1.0/143, 1.0/144,
  1.0/145, 1.0/146, 1.0/147, 1.0/148, 1.0/149, 1.0/150, 1.0/151, 1.0/152, 1.0/153, 1.0/154, 1.0/155, 1.0/156,
  1.0/157, 1.0/158, 1.0/159, 1.0/160, 1.0/161, 1.0/162, 1.0/163, 1.0/164, 1.0/165, 1.0/166, 1.0/167, 1.0/168,
  1.0/169, 1.0/170, 1.0/171, 1.0/172, 1.0/173, 1.0/174, 1.0/175, 1.0/176, 1.0/177, 1.0/178, 1.0/179, 1.0/180,
  1.0/181, 1.0/182, 1.0/183, 1.0/184, 1.0/185, 1.0/186, 1.0/187, 1.0/188, 1.0/189, 1.0/190, 1.0/191, 1.0/192,
  1.0/193, 1.0/194, 1.0/195, 1.0/196, 1.0/197, 1.0/198, 1.0/199, 1.0/200, 1.0/201, 1.0/202, 1.0/203, 1.0/204,
  1.0/205, 1.0/206, 1.0/207, 1.0/208, 1.0/209, 1.0/210, 1.0/211, 1.0/212, 1.0/213, 1.0/214, 1.0/215, 1.0/216,
  1.0/217, 1.0/218, 1.0/219, 1.0/220, 1.0/221, 1.0/222, 1.0/223, 1.0/224, 1.0/225, 1.0/226, 1.0/227, 1.0/228,
  1.0/229, 1.0/230, 1.0/231, 1.0/232, 1.0/233, 1.0/234, 1.0/235, 1.0/236, 1.0/237, 1.0/238, 1.0/239, 1.0/240,
  1.0/241, 1.0/242, 1.0/243, 1.0/244, 1.0/245, 1.0/246, 1.0/247, 1.0/248, 1.0/249, 1.0/250, 1.0/251, 1.0/252,
  1.0/253, 1.0/254, 1.0/255};

static double I_top(int mm, double c) {
  double term = RCP[mm + 1], sum = term;
  for (int j = 0; j < 200 && j + mm + 2 < 256; j++) {
    term *= -c * RCP[j + mm + 2];
    sum += term;
    if (fabs(term) <= 1e-17 * fabs(sum)) break;
  }
  return sum;
}

/* ec = e^{-|c|} (used for |c| > 2 only; the caller has it from exponentials it already holds) */
static void IK(int mmax, double c, double ec, double *I) {
  if (c >= -2) {
    int up = 0; /* I_0 .. I_{up-1} by the upward recurrence */
    if (c > 2) {
      const double ic = 1 / c;
      I[0] = (1 - ec) * ic;
      up = 1;
      while (up <= mmax && up < c) {
        I[up] = (1 - up * I[up - 1]) * ic;
        up++;
      }
    }
    if (up <= mmax) {
      I[mmax] = I_top(mmax, c);
      for (int mm = mmax; mm > up; mm--) I[mm - 1] = (1 - c * I[mm]) * RCP[mm];
    }
    return;
  }
  const double cp = -c, e = ec, icp = 1 / cp;
  I[0] = (1 - e) * icp;
  int up = 1;
  while (up <= mmax && up < cp) {
    I[up] = (up * I[up - 1] - e) * icp;
    up++;
  }
  if (up <= mmax) {
    I[mmax] = e * I_top(mmax, -cp);
    for (int mm = mmax; mm > up; mm--) I[mm - 1] = (cp * I[mm] + e) * RCP[mm];
  }
}

/* W_m = int_0^X e^{-alpha (X - z)} e^{-mu z} (z/X)^m dz, m = 0..mmax, given emu = e^{-mu X} and
 * ea = e^{-alpha X} */
static void Wm(int mmax, double alpha, double mu, double X, double emu, double ea, double *W) {
  const double c = (alpha - mu) * X;
  /* e^{-|c|} as a ratio of the two exponentials (the smaller over the larger; an underflowed
   * denominator means |c| is beyond 700, where e^{-|c|} is 0 to double precision) */
  double ec = 0;
  if (c > 2)
    ec = emu > 0 ? ea / emu : 0;
  else if (c < -2)
    ec = ea > 0 ? emu / ea : 0;
  IK(mmax, c, ec, W);
  const double f = X * (c >= -2 ? emu : ea);
  for (int mm = 0; mm <= mmax; mm++) W[mm] *= f;
}

/* W_0 alone (the products of two exponentials, n^2 of them per creep term): the same formulas
 * as Wm, inline */
static inline double W0(double alpha, double mu, double X, double emu, double ea) {
  const double d = alpha - mu, c = d * X;
  if (c > 2 || c < -2) return (emu - ea) / d; /* both kept: no ratio can overflow */
  return c != 0 ? X * emu * (-expm1(-c) / c) : X * emu;
}

/* p(x) = p0 + r x - sum_i d_i (1 - e^{-x/tau_i}) (and dp/dx): no large constant cancels here */
double setae_cf_pressure(const setae_cf_memory *m, double p0, const double *d, double x, double *dpdx) {
  double p = p0 + m->r * x, dp = m->r;
  for (size_t i = 0; i < m->n; i++) {
    if (d[i] == 0) continue;
    const double z = x / m->tau[i], e = exp(-z);
    p += d[i] * (z < 0.5 ? expm1(-z) : e - 1); /* e - 1 loses < 2 bits for z >= 1/2 */
    dp -= d[i] * e / m->tau[i];
  }
  if (dpdx) *dpdx = dp;
  return p;
}

#define CF_MMAX 24

double setae_cf_schapery_G(const setae_cf_memory *m, double p0, const double *d, double x1,
                           double *x0_io, double hint) {
  return setae_cf_schapery_G_dx(m, p0, d, x1, x0_io, hint, NULL);
}

/* dG/dx1 = 2 rho p1 p'(x1) + sum_k (h_k/theta_k) (p1^2 - S_k/theta_k), S_k the memory integral
 * of term k (x0 does not move with x1) */
double setae_cf_schapery_G_dx(const setae_cf_memory *m, double p0, const double *d, double x1,
                              double *x0_io, double hint, double *dGdx) {
  if (dGdx) *dGdx = 0.0;
  const size_t n = m->n;
  if (!(isfinite(p0) && isfinite(x1))) return NAN;
  double *D = m->D, *eX = m->eX, *eK = m->eK;
  unsigned char *slow = m->slow;
  const double *rtau = m->rtau; /* 1/tau_i */
  if (!(x1 > 0)) return 0.0;
  double dp1;
  const double p1 = setae_cf_pressure(m, p0, d, x1, &dp1);
  if (p1 >= 0) return 0.0; /* still in compression */
  /* x0: p(x0) = 0 on [0, x1], p decreasing; safeguarded Newton. G depends on x0 only at third
   * order (p^2 has a double zero there). */
  double x0 = 0;
  if (x0_io && isfinite(*x0_io) && *x0_io <= x1) {
    x0 = *x0_io;
  } else if (p0 > 0) {
    double lo = 0, hi = x1;
    double x = hint > lo && hint < hi ? hint : lo + (hi - lo) * p0 / (p0 - p1);
    for (int it = 0; it < 100; it++) {
      double dp, f = setae_cf_pressure(m, p0, d, x, &dp);
      if (f > 0)
        lo = x;
      else
        hi = x;
      double xn = dp < 0 ? x - f / dp : 0.5 * (lo + hi);
      /* a converged Newton step ends the search (x itself is one end of the bracket now, so the
       * safeguard below would bisect away from it): a step below 1e-7 of the window x1 - x
       * leaves an error of its square, ~1e-14 of the window, and G depends on x0 only at third
       * order */
      if (fabs(xn - x) <= fmax(1e-7 * (x1 - fmax(x, xn)), 1e-13 * x1) && xn >= lo && xn <= hi) {
        x = xn;
        break;
      }
      if (!(xn > lo && xn < hi)) xn = 0.5 * (lo + hi);
      double step = fabs(xn - x);
      x = xn;
      if (step <= 1e-13 * x1 || hi - lo <= 1e-13 * x1) break;
    }
    x0 = x;
  }
  if (x0_io) *x0_io = x0;
  const double X = x1 - x0, r = m->r;
  /* on [t0, t], s = (u - t0)/X: p = P0 + r X s - sum_i D_i (1 - e^{-lambda_i X s}). Terms slow
   * on the window (lambda X <= 1) whose weight is large next to p go into a polynomial in s by
   * their Taylor series (so that their D_i never cancel against a constant); the others stay
   * exponentials. */
  const double P0 = x0 > 0 ? setae_cf_pressure(m, p0, d, x0, NULL) : p0;
  double c[CF_MMAX + 1] = {0}, c2[2 * CF_MMAX + 1] = {0}, W[2 * CF_MMAX + 1];
  int M = 1;
  c[0] = P0;
  c[1] = r * X;
  for (size_t i = 0; i < n; i++) {
    D[i] = d[i] == 0 ? 0.0 : d[i] * exp(-x0 / m->tau[i]);
    const double lx = X / m->tau[i];
    eX[i] = exp(-lx);
    if (D[i] == 0) continue;
    if (lx > 1 || fabs(D[i]) <= 8 * fabs(p1)) {
      /* fast on the window, or small enough that its square cannot cancel: an exponential */
      c[0] -= D[i];
      slow[i] = 0;
      continue;
    }
    slow[i] = 1;
    double term = D[i];
    for (int mm = 1; mm <= CF_MMAX; mm++) {
      term *= -lx / mm;
      c[mm] += term;
      if (mm > M) M = mm;
      if (fabs(term) <= 1e-18 * fabs(D[i])) break;
    }
  }
  for (int a = 0; a <= M; a++)
    for (int b = 0; b <= M; b++) c2[a + b] += c[a] * c[b];
  for (size_t k = 0; k < n; k++) eK[k] = exp(-X / m->theta[k]);
  double G = m->rho * p1 * p1, dG = 2 * m->rho * p1 * dp1;
  for (size_t k = 0; k < n; k++) {
    if (m->h[k] == 0) continue; /* a merged term */
    const double al = 1 / m->theta[k], ea = eK[k];
    Wm(2 * M, al, 0.0, X, 1.0, ea, W);
    double S = 0;
    for (int mm = 0; mm <= 2 * M; mm++) S += c2[mm] * W[mm];
    for (size_t i = 0; i < n; i++) {
      if (D[i] == 0 || slow[i]) continue;
      const double li = 1 / m->tau[i];
      Wm(M, al, li, X, eX[i], ea, W);
      double sp = 0;
      for (int mm = 0; mm <= M; mm++) sp += c[mm] * W[mm];
      S += 2 * D[i] * sp;
      double pairs = D[i] * W0(al, 2 * li, X, eX[i] * eX[i], ea);
      for (size_t j = i + 1; j < n; j++)
        if (D[j] != 0 && !slow[j]) pairs += 2 * D[j] * W0(al, li + rtau[j], X, eX[i] * eX[j], ea);
      S += D[i] * pairs;
    }
    G += m->h[k] / m->theta[k] * S;
    dG += m->h[k] / m->theta[k] * (p1 * p1 - S / m->theta[k]);
  }
  if (dGdx) *dGdx = dG;
  return G;
}
