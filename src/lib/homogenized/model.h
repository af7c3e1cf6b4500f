/* model.h: the contact DAE of a scene (private): state layout, residual, edge history, force. */
#ifndef SETAE_MODEL_H
#define SETAE_MODEL_H

#include <gsl/gsl_math.h> /* M_PI */
#include <stddef.h>

#include "setae/scene.h"
#include "setae/solver.h"

/* State layout (n Prony terms):
 *   y[0..n-1]   X_i  = int exp(-(t-u)/tau_i) d delta0(u)                    (relaxation kernel)
 *   y[n..2n-1]  M_i  = int_0^s p_i(v,t) dv / k_inf                          (force moments)
 *   y[2n]       s    = a^2                                                  (algebraic)
 * and under force control also
 *   y[2n+1]     d    = delta0, the punch displacement (an unknown)
 *   y[2n+2..]   Y_k  = int exp(-(t-u)/theta_k) dQ(u), k < n                 (creep kernel, eq. 28)
 * and under law = schapery, from index iz on, per creep term k the moments (k*(n+2) + ...)
 *   P_k = int_{t_m}^t e^{-(t-u)/theta_k} Ah(u)^2 du,   L_k = int e^{..} Ah du,
 *   N_ki = int e^{..} Ah e_i du,   e_i(u) = exp(-(u - t_m)/tau_i),   Ah = A - A(t_m),
 * where A(t) = delta0 + sum g_i X_i, so that the pressure at a point v in contact is
 *   p(v,u)/k_inf = Ah(u) + beta(v) - sum_i c_i(v) e_i(u),  beta = A(t_m) - v/(2R),
 *   c_i = g_i X_i(t*) e^{-(t_m - t*)/tau_i}: separable, and the Schapery memory integral over
 * [t0(v), t] is a combination of the moments (minus their values at t0, looked up in the
 * unloading history) and closed-form exponential integrals.
 * Closed-form unloading (m->cf, model_cf.c, with the mathematics in schapery_cf.c): on a single unloading ramp of a displacement
 * protocol the rows of X_i and M_i become algebraic closed forms after t_m, there are no moment
 * states (nmom = 0), Schapery's functional is a closed form of (v, t), and model functions take
 * the integrator's time T = t - t_off with t_off = t_m. */

/* One IDA step of the loading history: the integrator's own interpolating polynomial of s and
 * X_i on [t0, t1], as Taylor coefficients at t1 (c[k][v] = y_v^(k)(t1)/k!, k <= q). */
typedef struct {
  double t0, t1;
  int q;
  double *c; /* (q+1) * (n+1): v = 0 is s, v = 1..n are X_i */
} setae_hist_step;

typedef struct {
  size_t n;                 /* Prony terms */
  const double *g, *tau;    /* relaxation terms (owned by the scene copy) */
  const double *h, *theta;  /* creep terms */
  double rho;               /* 1/(1 + sum g) */
  double k_inf, R;          /* foundation stiffness, punch radius */
  setae_adhesion_law law;
  double dl_max;            /* SLP */
  const setae_protocol *prot;
  int force;                /* force-controlled protocol */
  int shr;                  /* step-hold-retract */
  double V;                 /* retraction speed after t_hold (force shr) */
  double d_hold;            /* delta0 at t_hold (force shr), known at run time */
  size_t seg;               /* protocol piece the integrator is on */
  int seg_force;            /* 1 while the active piece is force-controlled */
  setae_phase phase;
  double t_m, s_m;          /* start of unloading, contact area then */
  double s0;                /* contact area at 0+ (the instantaneous zone) */
  /* displacement control: exact loading history at the knots */
  size_t nk_load;
  double *X_knot;           /* X_i at knots, [k*n + i] */
  /* force control: the integrator's step polynomials during loading */
  setae_hist_step *hist;
  size_t nhist, caphist;
  /* pc and schapery laws */
  double pc;                /* p_c / k_inf [length] */
  size_t iz, nmom;          /* first moment index, number of moments */
  double A_m;               /* A(t_m) */
  setae_hist_step *uh;      /* unloading history: [Ah, moments...] per step */
  size_t nuh, capuh;
  double *cwork;            /* n + 3 nmom work */
  /* closed-form Schapery memory (model_cf.c, schapery_cf.c): no moment states */
  int cf;
  double cf_r, cf_dm;       /* unloading rate, delta0(t_m) */
  double *cf_a;             /* a_i, then work (8 n) */
  unsigned char *cf_slow;   /* n: term i Taylor-expanded in the current evaluation */
  /* while cf_cache_on: each point's coefficients (p0, d_i) and tensile onset x0, which do not
   * depend on t, kept for the last few points v (slot 0 v = 0, slot 1 v = s_m, the others in
   * turn): SETAE_CF_CACHE slots of (v, p0, x0, d[n]); cf_begin empties it */
  double *cf_cache;
  double cf_x0_hint; /* the last onset found while cf_cache_on: where the next search starts */
  int cf_cache_on;
  unsigned cf_cache_next;
  /* fast Prony terms merged into the relaxed modulus on unloading (closed form only) */
  double merge_tol;         /* budget for the pressure bound, relative to k_inf delta_scale */
  size_t n_merged;
  double merge_bound;       /* the bound of the merged terms (same units) */
  double *red;              /* 3n + 0: g, h, theta of the reduced material, padded to n */
  /* the integrator's clock: model functions take T = t - t_off (t_off = t_m on the closed-form
   * unloading, so that t - t_m is exact however short the unloading is next to t_m) */
  double t_off;
  /* the square-root clock of a force-controlled piece that unloads to Q = 0 at t_e (eq. 41 near
   * detachment: a^2 and delta0 go as sqrt(t_e - t), singular in t, linear in T): t = t_e -
   * (u0 - T)^2, u0 = sqrt(t_e - t_k), so T runs from 0 at t_k to u0 at t_e */
  int clock_sq;
  double clk_te, clk_u0;
  /* scales */
  double delta_scale, s_scale, red_Q_scale, Q_scale, t_scale;
  /* work */
  double *E;                /* n: exp(-(t - t*)/tau_i) X_i(t*) */
} setae_model;

/* flags: SETAE_MODEL_INTEGRATED integrates the internal variables on unloading (and the Schapery
 * memory by its moment states) even where the closed-form unloading applies. */
enum { SETAE_MODEL_INTEGRATED = 1 };
int setae_model_init(setae_model *m, const setae_scene *scene, int flags);
void setae_model_free(setae_model *m);

size_t setae_model_neq(const setae_model *m);
/* index of d (force control) */
size_t setae_model_id(const setae_model *m);

/* delta0 and its rate at t (state-dependent under force control). */
double setae_model_delta(const setae_model *m, const double y[], double t);
double setae_model_rate(const setae_model *m, const double yp[]);
/* the prescribed force on the current piece (force control) */
double setae_model_Qprescribed(const setae_model *m, double t);

/* Edge history of the point v (= r^2) at integrator time T: fills m->E, returns t*(v)
 * (absolute). The _abs form takes an absolute time. */
double setae_model_edge_history(setae_model *m, double v, double T);
double setae_model_edge_history_abs(setae_model *m, double v, double t);

/* Reduced pressure p(r,t)/k_inf at v = r^2 <= s, after setae_model_edge_history(m, v, t). */
double setae_model_pressure_at(const setae_model *m, const double y[], double t, double v);

/* Q(t) = pi k_inf (s delta0 - s^2/(4R) + sum M_i) and dQ/dt from y, y'. */
double setae_model_force(const setae_model *m, const double y[], double t);
double setae_model_force_rate(const setae_model *m, const double y[], const double yp[],
                              double t);

/* Residual F(t, y, y') of the active phase. */
int setae_model_residual(setae_model *m, double t, const double y[], const double yp[],
                         double F[]);
/* The residual on the integrator's clock: on the square-root clock the differential rows, affine
 * in y' (F = A y' + b), become (dt/dT) F(y, dy/dT / (dt/dT)) = A dy/dT + (dt/dT) b, regular
 * in T; work holds neq. Otherwise the residual itself. */
int setae_model_residual_clock(setae_model *m, double T, const double y[], const double yp[],
                               double F[], double *work);

/* Consistent y (algebraic parts) and y' for the active phase at t. 0 on success. */
int setae_model_consistent(setae_model *m, double t, double y[], double yp[]);

/* Appends the last IDA step's polynomial (force-controlled loading). 0 on success. */
int setae_model_hist_push(setae_model *m, double t0, double t1, int q, const double *coef);
/* The same for the unloading history of the Schapery law: coef has (q+1)*(1+nmom) entries. */
int setae_model_uhist_push(setae_model *m, double t0, double t1, int q, const double *coef);
/* A(t) = delta0 + sum g_i X_i and its k-th derivative from the k-th derivative of y. */
double setae_model_A(const setae_model *m, const double y[], double t);

/* Schapery functional at the edge point v (eq. 59, reduced: divided by k_inf^2):
 *   G = rho p^2 + sum_k (h_k/theta_k) int_{t0}^t e^{-(t-u)/theta_k} p(v,u)^2 du.
 * incubation = 1 uses t0 = t_m without a lookup (the edge at t_m has p = 0). */
double setae_model_schapery_G(setae_model *m, const double y[], double t, double v, int incubation);
/* Incubation-end root function of the active law at t (decreasing/increasing through 0 at the
 * end of incubation; see the solver for the directions). */
double setae_model_incubation_fn(setae_model *m, const double y[], double t);

/* absolute time of the integrator time T, and x = t - t_m (exact when t_off = t_m) */
static inline double setae_model_abs_t(const setae_model *m, double T) {
  if (m->clock_sq) {
    const double w = m->clk_u0 - T;
    return m->clk_te - w * w;
  }
  return T + m->t_off;
}
/* the integrator time of the absolute time t, and dt/dT at T */
static inline double setae_model_clock_T(const setae_model *m, double t) {
  if (m->clock_sq) {
    const double r = m->clk_te - t;
    return m->clk_u0 - sqrt(r > 0 ? r : 0);
  }
  return t - m->t_off;
}
static inline double setae_model_clock_rate(const setae_model *m, double T) {
  return m->clock_sq ? 2 * (m->clk_u0 - T) : 1.0;
}
static inline double setae_model_cf_x(const setae_model *m, double T) { return T + (m->t_off - m->t_m); }

/* Closed-form unloading (model_cf.c). eligible: displacement control, law schapery and
 * one linear unloading piece from t_m. begin: coefficients from the state y at t_m (A_m set). */
#define SETAE_CF_CACHE 4
int setae_model_cf_eligible(const setae_model *m);
int setae_model_cf_begin(setae_model *m, const double y[]);
double setae_model_schapery_G_cf(setae_model *m, double t, double v);
/* the same and dG/dt (integrator clock; NULL: not wanted) */
double setae_model_schapery_G_cf_dt(setae_model *m, double t, double v, double *dGdt);
void setae_model_cf_F(const setae_model *m, double u, double *F);
/* On unloading in the closed-form formulation: X_i and M_i (and their rates, if yp) from the
 * closed forms at t, given s = y[2n] (and s' = yp[2n]); no-op otherwise. */
void setae_model_cf_fill(setae_model *m, double t, double y[], double yp[]);

/* Dense IDA Jacobian dF/dy + cj dF/dy' of the closed-form formulation (column-major, ld = neq),
 * rr the residual at (t, y, yp). 0 on success. */
int setae_model_jacobian_cf(setae_model *m, double t, double cj, const double y[], const double yp[],
                            const double rr[], double *J, size_t ld);

#endif
