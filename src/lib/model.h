/* model.h: the contact DAE of a scene (private): state layout, residual, edge history, force. */
#ifndef SETAE_MODEL_H
#define SETAE_MODEL_H

#include <gsl/gsl_math.h> /* M_PI */
#include <stddef.h>

#include "setae/scene.h"
#include "setae/solver.h"

/* State layout: y[0..n-1] = X_i, y[n..2n-1] = M_i, y[2n] = s = a^2. */
typedef struct {
  size_t n;                 /* Prony terms */
  const double *g, *tau;    /* material terms (owned by the scene copy) */
  double rho;               /* 1/(1 + sum g) */
  double k_inf, R;          /* foundation stiffness, punch radius */
  setae_adhesion_law law;
  double dl_max;            /* SLP */
  const setae_protocol *prot;
  size_t seg;               /* protocol piece the integrator is on */
  setae_phase phase;
  double t_m, s_m;          /* start of unloading, contact area then */
  /* loading history for the exact lookup t*(s), X_i(t*) (displacement control) */
  size_t nk_load;           /* knots 0..nk_load-1 lie in the loading stage */
  double *X_knot;           /* X_i at those knots, [k*n + i] */
  /* scales */
  double delta_scale, s_scale, red_Q_scale, t_scale;
  /* work */
  double *E;                /* n: exp(-(t - t*)/tau_i) X_i(t*) */
} setae_model;

/* Allocates the work arrays and the loading history for the scene. */
int setae_model_init(setae_model *m, const setae_scene *scene);
void setae_model_free(setae_model *m);

size_t setae_model_neq(const setae_model *m);

/* delta0 and its rate on the current piece. */
double setae_model_delta(const setae_model *m, double t);
double setae_model_rate(const setae_model *m);

/* Edge history of the point v = s: fills m->E and returns t*(s); the pressure terms at that point
 * are p_i(s,t)/k_inf = g_i (X_i(t) - E_i). */
double setae_model_edge_history(setae_model *m, double s, double t);

/* Reduced edge pressure p(a,t)/k_inf = delta0 - s/(2R) + sum g_i (X_i - E_i), after
 * setae_model_edge_history. Also d/ds at fixed t: -Psi(t - t*)/(2R). */
double setae_model_edge_pressure(const setae_model *m, const double y[], double t);

/* Q(t) = pi k_inf (s delta0 - s^2/(4R) + sum M_i). */
double setae_model_force(const setae_model *m, const double y[], double t);
/* dQ/dt from y and y'. */
double setae_model_force_rate(const setae_model *m, const double y[], const double yp[],
                              double t);

/* Residual F(t, y, y') of the active phase; returns 0. */
int setae_model_residual(setae_model *m, double t, const double y[], const double yp[],
                         double F[]);

/* Consistent y (algebraic s) and y' for the active phase at time t, keeping X, M. Returns 0 on
 * success, nonzero if the algebraic equation has no solution in [0, s_m]. */
int setae_model_consistent(setae_model *m, double t, double y[], double yp[]);

#endif
