/* discrete_ref.c: the independent small-N reference of the pillar array (eq. 19): forces
 * eliminated by a dense Cholesky solve, hereditary variables by CVODE with rootfinding, events by
 * the avalanche rule (setae/discrete_reference.h). */
#include "setae/discrete_reference.h"

#include <cvode/cvode.h>
#include <float.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "setae/error.h"
#include "setae/reference.h"
#include "util/numerics.h"

/* a pillar within EV_TOL of its threshold (scaled root-function units) is past it at an event */
#define EV_TOL 1e-10

typedef struct {
  const setae_discrete_reference *in;
  size_t n, m;        /* pillars, creep terms */
  size_t nu, neq;     /* u states (m n), all states (u, then v for schapery; >= 1) */
  int schap;
  double rho, E, Pc, dl, L, Ps, Tq;
  double *theta, *h;  /* m */
  double *C;          /* n*n, diagonal c0 */
  double *Lf;         /* Cholesky factor of C_SS (ns x ns, packed) */
  double *P, *w, *U, *W, *b, *dU; /* n each */
  double *zero;       /* neq zeros (the state at 0+) */
  unsigned char *att, *inert, *tensile, *left, *joined, *mark_d, *mark_t, *touched;
  size_t *S, ns;
  size_t piece;       /* protocol piece of the current integration */
  int dq_on;          /* 1 on unloading: the dQ/dt root is live */
  int reinit;         /* set when an event changed the state or the set */
  int err;            /* a Cholesky failure inside a callback */
  setae_discrete_reference_summary *sum;
} dref;

static double delta_at(const dref *d, double t) {
  return setae_protocol_value_on(d->in->protocol, d->piece, t);
}

/* Cholesky factor of C_SS for the current set S. */
static int dref_factor(dref *d) {
  d->ns = 0;
  for (size_t j = 0; j < d->n; j++)
    if (d->att[j]) d->S[d->ns++] = j;
  const size_t ns = d->ns;
  if (!ns) return SETAE_OK;
  for (size_t a = 0; a < ns; a++)
    for (size_t c = 0; c < ns; c++) d->Lf[a * ns + c] = d->C[d->S[a] * d->n + d->S[c]];
  gsl_matrix_view A = gsl_matrix_view_array(d->Lf, ns, ns);
  return gsl_linalg_cholesky_decomp1(&A.matrix) == GSL_SUCCESS ? SETAE_OK : SETAE_ERR_SOLVER;
}

/* Solves C_SS x = b in place (b of length ns). */
static int dref_solve(dref *d, double *b) {
  gsl_matrix_view A = gsl_matrix_view_array(d->Lf, d->ns, d->ns);
  gsl_vector_view x = gsl_vector_view_array(b, d->ns);
  return gsl_linalg_cholesky_svx(&A.matrix, &x.vector) == GSL_SUCCESS ? SETAE_OK : SETAE_ERR_SOLVER;
}

/* The forces at the state u (m x n, u[i n + k]) and punch displacement delta on the current set:
 *   U_k = sum_i h_i u_ik,  C_SS W_S = E g_S - C_SF U_F,  P_S = (W_S - U_S)/rho,  P_F = 0,
 * and with want_w the tip displacements w = C W/E (w_S = g_S exactly). */
static int dref_forces(dref *d, const double *u, double delta, int want_w) {
  const size_t n = d->n;
  for (size_t k = 0; k < n; k++) {
    double s = 0;
    for (size_t i = 0; i < d->m; i++) s += d->h[i] * u[i * n + k];
    d->U[k] = s;
    d->P[k] = 0;
    d->W[k] = s;
  }
  for (size_t a = 0; a < d->ns; a++) {
    const size_t j = d->S[a];
    double s = d->E * (delta - d->in->f[j]);
    for (size_t k = 0; k < n; k++)
      if (!d->att[k]) s -= d->C[j * n + k] * d->U[k];
    d->b[a] = s;
  }
  if (d->ns && dref_solve(d, d->b)) return SETAE_ERR_SOLVER;
  for (size_t a = 0; a < d->ns; a++) {
    const size_t j = d->S[a];
    d->W[j] = d->b[a];
    d->P[j] = (d->b[a] - d->U[j]) / d->rho;
  }
  if (want_w)
    for (size_t j = 0; j < n; j++) {
      if (d->att[j]) {
        d->w[j] = delta - d->in->f[j];
        continue;
      }
      double s = 0;
      for (size_t k = 0; k < n; k++) s += d->C[j * n + k] * d->W[k];
      d->w[j] = s / d->E;
    }
  return SETAE_OK;
}

static double dref_Q(const dref *d) {
  double Q = 0;
  for (size_t a = 0; a < d->ns; a++) Q += d->P[d->S[a]];
  return Q;
}

/* dQ/dt at the state u, after dref_forces: U'_k = sum_i h_i (P_k - u_ik)/theta_i and
 * rho P_S' = C_SS^(-1) (E g' 1_S - C_SF U'_F) - U'_S. */
static int dref_dQdt(dref *d, const double *u, double rate, double *dQ) {
  const size_t n = d->n;
  for (size_t k = 0; k < n; k++) {
    double s = 0;
    for (size_t i = 0; i < d->m; i++) s += d->h[i] * (d->P[k] - u[i * n + k]) / d->theta[i];
    d->dU[k] = s;
  }
  for (size_t a = 0; a < d->ns; a++) {
    const size_t j = d->S[a];
    double s = d->E * rate;
    for (size_t k = 0; k < n; k++)
      if (!d->att[k]) s -= d->C[j * n + k] * d->dU[k];
    d->b[a] = s;
  }
  if (d->ns && dref_solve(d, d->b)) return SETAE_ERR_SOLVER;
  double q = 0;
  for (size_t a = 0; a < d->ns; a++) q += d->b[a] - d->dU[d->S[a]];
  *dQ = q / d->rho;
  return SETAE_OK;
}

/* The scaled criterion of pillar j in its present state (rising through 0 = event), after
 * dref_forces with w. v: the schapery memory (m x n) or NULL. sweep: the linear form of the
 * schapery criterion at 0+ (no memory). */
static double dref_crit(const dref *d, size_t j, double delta, const double *v, int sweep) {
  if (d->inert[j]) return -1;
  const double g = delta - d->in->f[j], P = d->P[j];
  if (!d->att[j]) return (g - d->w[j]) / d->L;
  switch (d->in->law) {
  case SETAE_ADHESION_NONE: return -P / d->Ps;
  case SETAE_ADHESION_SLP: return -(g + d->dl) / d->L;
  case SETAE_ADHESION_PC: return -(P + d->Pc) / d->Pc;
  case SETAE_ADHESION_SCHAPERY:
  default:
    if (sweep) return -(P + d->Pc / sqrt(d->rho)) / d->Pc;
    if (!(P < 0)) return -1;
    {
      double G = d->rho * P * P;
      for (size_t i = 0; v && i < d->m; i++) G += d->h[i] * v[i * d->n + j];
      return G / (d->Pc * d->Pc) - 1;
    }
  }
  return -1;
}

/* The schapery memory of pillar j restarts: t0_j = t, v_j = 0. */
static void dref_reset_memory(dref *d, double *v, size_t j) {
  for (size_t i = 0; i < d->m; i++) v[i * d->n + j] = 0;
  d->reinit = 1;
}

/* The event rule at one instant (state u, v held; delta the punch displacement): recompute,
 * detach or touch every pillar past its criterion (fired[j]: its root fired), repeat until none
 * is. Updates the summary's counters.
 * Schapery (v given): tens_root[j] (may be NULL) says that pillar j's tensile-crossing root fired
 * at t, so that t0_j = t whatever the sign of the force recomputed there (it is 0 or a roundoff
 * below: the root is located where -P_j first reaches >= 0, often exactly 0). The memory of a
 * pillar is kept through the instant only when it was already tensile at t- (P_j(t-) < 0, the
 * forces of the first round, on the set before the instant); every other attached pillar that is
 * tensile in some round restarts its memory at t (a jump from compressive to tensile). The sign at
 * t- is taken from the state itself, never from a flag carried over from an earlier event (the
 * force may have turned compressive and back in between without an event). */
static int dref_resolve(dref *d, double t, const double *u, double *v, double delta,
                        const int *fired, const int *tens_root, int sweep) {
  const size_t n = d->n;
  size_t ndet = 0;
  memset(d->left, 0, n);
  memset(d->joined, 0, n);
  for (size_t it = 0; it < 2 * n + 4; it++) {
    if (dref_forces(d, u, delta, 1)) return SETAE_ERR_SOLVER;
    if (d->schap && v) {
      if (it == 0)
        for (size_t j = 0; j < n; j++) {
          d->tensile[j] = d->att[j] && d->P[j] < 0; /* the sign at t- */
          if (d->att[j] && tens_root && tens_root[j]) {
            dref_reset_memory(d, v, j);
            d->tensile[j] = 1;
          }
        }
      for (size_t a = 0; a < d->ns; a++) {
        const size_t j = d->S[a];
        if (d->P[j] < 0 && !d->tensile[j]) {
          dref_reset_memory(d, v, j);
          d->tensile[j] = 1;
        }
      }
    }
    size_t nd = 0, nt = 0;
    for (size_t j = 0; j < n; j++) {
      d->mark_d[j] = d->mark_t[j] = 0;
      if (d->inert[j] || (!d->att[j] && d->left[j])) continue;
      const double c = dref_crit(d, j, delta, v, sweep);
      if (!isfinite(c)) return SETAE_ERR_SOLVER;
      /* a pillar that touched at this instant (P = 0 there) leaves again only when clearly past */
      const int past = d->joined[j] ? c > EV_TOL : (c >= -EV_TOL || (it == 0 && fired && fired[j]));
      if (!past) continue;
      if (d->att[j]) d->mark_d[j] = 1, nd++;
      else d->mark_t[j] = 1, nt++;
    }
    if (!nd && !nt) {
      if (ndet) {
        d->sum->detach_instants++;
        d->sum->detach_events += ndet;
        if (ndet > d->sum->largest_avalanche) d->sum->largest_avalanche = ndet;
        if (!isfinite(d->sum->t_inc)) d->sum->t_inc = t;
      }
      if (d->ns > d->sum->n_contact_max) d->sum->n_contact_max = d->ns;
      return SETAE_OK;
    }
    for (size_t j = 0; j < n; j++) {
      if (d->mark_d[j]) {
        d->att[j] = 0;
        d->left[j] = 1;
        d->tensile[j] = 0;
        ndet++;
      } else if (d->mark_t[j]) {
        d->att[j] = 1;
        d->joined[j] = 1;
        d->tensile[j] = 0;
        d->sum->touch_events++;
        if (!d->touched[j]) d->touched[j] = 1;
        if (d->in->x && d->in->y) {
          const double r = hypot(d->in->x[j], d->in->y[j]);
          if (!(r <= d->sum->r_contact_max)) d->sum->r_contact_max = r;
        }
      }
    }
    d->reinit = 1;
    if (dref_factor(d)) return SETAE_ERR_SOLVER;
  }
  return SETAE_ERR_SOLVER; /* the avalanche did not settle */
}

/* The step at 0+: an elastic sweep of delta from 0 to v0 with u = 0, exactly from one event value
 * to the next (every criterion is linear in delta on a fixed set). */
static int dref_sweep(dref *d, double v0) {
  const size_t n = d->n;
  double dc = 0;
  if (!(v0 > 0)) return SETAE_OK;
  double *ca = d->dU; /* criteria at dc (scratch) */
  int *fired = calloc(n, sizeof *fired);
  if (!fired) return SETAE_ERR_NOMEM;
  /* the pillars at f = 0 are touched at delta = 0 itself, as the punch moves on */
  int any = 0;
  for (size_t j = 0; j < n; j++) any |= fired[j] = !d->inert[j] && d->in->f[j] == 0;
  int st = any ? dref_resolve(d, 0.0, d->zero, NULL, 0.0, fired, NULL, 1) : SETAE_OK;
  if (st) {
    free(fired);
    return st;
  }
  st = SETAE_ERR_SOLVER; /* unless the sweep reaches v0 */
  for (size_t it = 0; it < 4 * n + 8; it++) {
    if ((st = dref_forces(d, d->zero, dc, 1))) break;
    for (size_t j = 0; j < n; j++) ca[j] = dref_crit(d, j, dc, NULL, 1);
    if ((st = dref_forces(d, d->zero, v0, 1))) break;
    double best = INFINITY;
    for (size_t j = 0; j < n; j++) {
      const double cb = dref_crit(d, j, v0, NULL, 1);
      if (!isfinite(ca[j]) || !isfinite(cb)) {
        st = SETAE_ERR_SOLVER;
        break;
      }
      fired[j] = 0;
      if (ca[j] < 0 && cb >= 0) {
        const double x = dc + (v0 - dc) * (-ca[j] / (cb - ca[j]));
        if (x < best) best = x;
      }
    }
    if (st) break;
    if (!isfinite(best)) break; /* nothing more happens up to v0 (st is SETAE_OK) */
    if (best > v0) best = v0;
    /* fire every pillar whose crossing is at best (to roundoff) */
    for (size_t j = 0; j < n; j++) {
      const double cb = dref_crit(d, j, v0, NULL, 1); /* forces still at v0 */
      if (ca[j] < 0 && cb >= 0) {
        const double x = dc + (v0 - dc) * (-ca[j] / (cb - ca[j]));
        fired[j] = x <= best + 1e-13 * fabs(v0);
      }
    }
    dc = best;
    if ((st = dref_resolve(d, 0.0, d->zero, NULL, dc, fired, NULL, 1))) break;
    if (dc >= v0) break;
    st = SETAE_ERR_SOLVER;
  }
  free(fired);
  return st;
}

/* ---- CVODE callbacks ------------------------------------------------------------------------ */

static int rhs(sunrealtype t, N_Vector y, N_Vector yd, void *ud) {
  dref *d = ud;
  const double *Y = N_VGetArrayPointer(y);
  double *D = N_VGetArrayPointer(yd);
  if (dref_forces(d, Y, delta_at(d, t), 0)) {
    d->err = 1;
    return -1;
  }
  const size_t n = d->n;
  int ok = 1;
  for (size_t i = 0; i < d->m; i++)
    for (size_t k = 0; k < n; k++) {
      D[i * n + k] = (d->P[k] - Y[i * n + k]) / d->theta[i];
      if (d->schap) {
        const double p = d->att[k] && d->P[k] < 0 ? d->P[k] : 0.0;
        D[d->nu + i * n + k] = (p * p - Y[d->nu + i * n + k]) / d->theta[i];
      }
    }
  if (d->nu == 0) D[0] = 0; /* the dummy state of an elastic material */
  for (size_t k = 0; k < d->neq; k++) ok &= isfinite(D[k]) != 0;
  return ok ? 0 : 1; /* recoverable: CVODE cuts the step */
}

static int roots(sunrealtype t, N_Vector y, sunrealtype *gout, void *ud) {
  dref *d = ud;
  const double *Y = N_VGetArrayPointer(y);
  const double delta = delta_at(d, t);
  const size_t n = d->n;
  if (dref_forces(d, Y, delta, 1)) {
    d->err = 1;
    return -1;
  }
  const double *v = d->schap ? Y + d->nu : NULL;
  for (size_t j = 0; j < n; j++) gout[j] = dref_crit(d, j, delta, v, 0);
  size_t r = n;
  if (d->schap)
    for (size_t j = 0; j < n; j++) gout[r++] = d->att[j] ? -d->P[j] / d->Ps : -1.0;
  if (d->dq_on) {
    double dQ = 0;
    if (dref_dQdt(d, Y, setae_protocol_rate_on(d->in->protocol, d->piece), &dQ)) {
      d->err = 1;
      return -1;
    }
    gout[r] = dQ * d->Tq / (d->Ps * (double)n);
  } else {
    gout[r] = -1;
  }
  for (size_t k = 0; k <= r; k++)
    if (!isfinite(gout[k])) return 1; /* never a NaN into CVODE's root loop */
  return 0;
}

/* ---- the driver ----------------------------------------------------------------------------- */

static int check_input(const setae_discrete_reference *in) {
  if (!in || !in->f || !in->C || !in->mat || !in->protocol) return SETAE_ERR_INVALID;
  if (in->n < 1 || in->n > 2000) return SETAE_ERR_INVALID;
  if (!(isfinite(in->c0) && in->c0 > 0 && isfinite(in->E_inf) && in->E_inf > 0))
    return SETAE_ERR_INVALID;
  if (setae_protocol_control(in->protocol) != SETAE_CONTROL_DISPLACEMENT) return SETAE_ERR_INVALID;
  switch (in->law) {
  case SETAE_ADHESION_NONE: break;
  case SETAE_ADHESION_SLP:
    if (!(isfinite(in->dl_max) && in->dl_max >= 0)) return SETAE_ERR_INVALID;
    break;
  case SETAE_ADHESION_PC:
  case SETAE_ADHESION_SCHAPERY:
    if (!(isfinite(in->P_c) && in->P_c > 0)) return SETAE_ERR_INVALID;
    break;
  default: return SETAE_ERR_INVALID;
  }
  if (!(in->rtol == 0 || (in->rtol >= 1e-14 && in->rtol <= 1e-6))) return SETAE_ERR_INVALID;
  if (!(isnan(in->t_stop) || in->t_stop == 0 || (isfinite(in->t_stop) && in->t_stop > 0)))
    return SETAE_ERR_INVALID;
  if (in->n_times && !in->times) return SETAE_ERR_INVALID;
  for (size_t k = 0; k < in->n_times; k++)
    if (!(isfinite(in->times[k]) && in->times[k] >= 0 && (k == 0 || in->times[k] >= in->times[k - 1])))
      return SETAE_ERR_INVALID;
  const size_t n = in->n;
  for (size_t j = 0; j < n; j++) {
    if (!(in->f[j] >= 0) || (isinf(in->f[j]) && in->f[j] < 0)) return SETAE_ERR_INVALID;
    for (size_t k = 0; k < j; k++) {
      const double a = in->C[j * n + k], b = in->C[k * n + j];
      if (!isfinite(a) || !isfinite(b) || fabs(a - b) > 1e-12 * fmax(fabs(a), fabs(b)))
        return SETAE_ERR_INVALID;
    }
  }
  return SETAE_OK;
}

static void dref_free(dref *d) {
  free(d->theta);
  free(d->C);
  free(d->att);
  free(d->S);
}

static int dref_init(dref *d, const setae_discrete_reference *in) {
  const size_t n = in->n, m = setae_material_nterms(in->mat);
  d->in = in;
  d->n = n;
  d->m = m;
  d->schap = in->law == SETAE_ADHESION_SCHAPERY;
  d->nu = m * n;
  d->neq = (d->schap ? 2 : 1) * d->nu;
  if (d->neq == 0) d->neq = 1;
  d->theta = malloc((2 * m + 1) * sizeof(double));
  d->C = malloc((2 * n * n + 6 * n + d->neq) * sizeof(double));
  d->att = calloc(8 * n, 1);
  d->S = malloc(n * sizeof(size_t));
  if (!d->theta || !d->C || !d->att || !d->S) return SETAE_ERR_NOMEM;
  d->h = d->theta + m;
  d->Lf = d->C + n * n;
  d->P = d->Lf + n * n;
  d->w = d->P + n;
  d->U = d->w + n;
  d->W = d->U + n;
  d->b = d->W + n;
  d->dU = d->b + n;
  d->zero = d->dU + n;
  for (size_t k = 0; k < d->neq; k++) d->zero[k] = 0;
  d->inert = d->att + n;
  d->tensile = d->inert + n;
  d->left = d->tensile + n;
  d->joined = d->left + n;
  d->mark_d = d->joined + n;
  d->mark_t = d->mark_d + n;
  d->touched = d->mark_t + n;
  int st = setae_reference_creep_spectrum(m, setae_material_g(in->mat), setae_material_tau(in->mat),
                                          d->theta, d->h, &d->rho);
  if (st) return st;
  for (size_t j = 0; j < n; j++) {
    for (size_t k = 0; k < n; k++) d->C[j * n + k] = j == k ? in->c0 : in->C[j * n + k];
    d->inert[j] = isinf(in->f[j]) != 0;
  }
  d->E = in->E_inf;
  d->Pc = in->P_c;
  d->dl = in->law == SETAE_ADHESION_SLP ? in->dl_max : 0;
  /* scales: L the largest |delta0| of the knots (+ dl_max), P_s one pillar's force at L */
  const size_t nk = setae_protocol_nknots(in->protocol);
  const double *kv = setae_protocol_knot_values(in->protocol);
  double L = 0;
  for (size_t k = 0; k < nk; k++) L = fmax(L, fabs(kv[k]));
  L += d->dl;
  d->L = L > 0 ? L : 1;
  d->Ps = d->E * d->L / in->c0;
  if (d->schap || in->law == SETAE_ADHESION_PC) d->Ps = fmax(d->Ps, d->Pc);
  d->Tq = 1;
  for (size_t i = 0; i < m; i++) d->Tq = i == 0 ? d->theta[i] : fmin(d->Tq, d->theta[i]);
  return SETAE_OK;
}

typedef struct {
  SUNContext ctx;
  N_Vector y, ab;
  SUNMatrix A;
  SUNLinearSolver LS;
  void *cv;
} cvode_t;

static void cvode_free(cvode_t *c) {
  if (c->LS) SUNLinSolFree(c->LS);
  if (c->A) SUNMatDestroy(c->A);
  if (c->cv) CVodeFree(&c->cv);
  if (c->y) N_VDestroy(c->y);
  if (c->ab) N_VDestroy(c->ab);
  if (c->ctx) SUNContext_Free(&c->ctx);
}

static int cvode_setup(cvode_t *c, dref *d, double rtol) {
  const sunindextype neq = (sunindextype)d->neq;
  if (SUNContext_Create(NULL, &c->ctx)) return SETAE_ERR_SOLVER;
  c->y = N_VNew_Serial(neq, c->ctx);
  c->ab = N_VNew_Serial(neq, c->ctx);
  c->A = SUNDenseMatrix(neq, neq, c->ctx);
  c->cv = CVodeCreate(CV_BDF, c->ctx);
  if (!c->y || !c->ab || !c->A || !c->cv) return SETAE_ERR_NOMEM;
  c->LS = SUNLinSol_Dense(c->y, c->A, c->ctx);
  if (!c->LS) return SETAE_ERR_NOMEM;
  N_VConst(0.0, c->y);
  double *ab = N_VGetArrayPointer(c->ab);
  for (size_t k = 0; k < d->neq; k++)
    ab[k] = k < d->nu ? rtol * 1e-2 * d->Ps : rtol * 1e-2 * d->Ps * d->Ps;
  const int nr = (int)(d->n * (d->schap ? 2 : 1) + 1);
  int *dir = malloc((size_t)nr * sizeof *dir);
  if (!dir) return SETAE_ERR_NOMEM;
  for (int k = 0; k < nr; k++) dir[k] = 1;
  int bad = CVodeInit(c->cv, rhs, 0.0, c->y) < 0 || CVodeSVtolerances(c->cv, rtol, c->ab) < 0 ||
            CVodeSetUserData(c->cv, d) < 0 || CVodeSetLinearSolver(c->cv, c->LS, c->A) < 0 ||
            CVodeSetMaxNumSteps(c->cv, 1000000) < 0 || CVodeRootInit(c->cv, nr, roots) < 0 ||
            CVodeSetRootDirection(c->cv, dir) < 0 || CVodeSetNoInactiveRootWarn(c->cv) < 0;
  free(dir);
  return bad ? SETAE_ERR_SOLVER : SETAE_OK;
}

/* writes the outputs at t_k <= t (right-continuous: after the events at t) */
static int emit(dref *d, const double *Y, double t, double delta, size_t *next, double *Q, double *P,
                int after_end) {
  const setae_discrete_reference *in = d->in;
  while (*next < in->n_times && (after_end || in->times[*next] <= t)) {
    if (!after_end && dref_forces(d, Y, delta, 0)) return SETAE_ERR_SOLVER;
    const int zero = after_end && d->ns == 0;
    const double nan_or_0 = zero ? 0.0 : NAN;
    if (Q) Q[*next] = after_end ? nan_or_0 : dref_Q(d);
    for (size_t j = 0; P && j < d->n; j++) P[*next * d->n + j] = after_end ? nan_or_0 : d->P[j];
    (*next)++;
  }
  return SETAE_OK;
}

static void candidate(dref *d, double t, double Q, int at_event) {
  setae_discrete_reference_summary *s = d->sum;
  if (!(t >= s->t_m)) return;
  if (!(Q >= s->Q_pulloff)) {
    s->Q_pulloff = Q;
    s->t_pulloff = t;
    s->pulloff_at_event = at_event;
  }
}

static int run(dref *d, cvode_t *c, double *Qo, double *Po) {
  const setae_discrete_reference *in = d->in;
  const setae_protocol *pr = in->protocol;
  setae_discrete_reference_summary *s = d->sum;
  const size_t nk = setae_protocol_nknots(pr), n = d->n;
  const double *kt = setae_protocol_knot_times(pr), *kv = setae_protocol_knot_values(pr);
  const double t_final = setae_protocol_t_final(pr);
  const double t_stop = (isnan(in->t_stop) || in->t_stop == 0) ? INFINITY : in->t_stop;
  const int retract_only = setae_protocol_is_step_hold_retract(pr) || setae_protocol_is_load_unload(pr);
  const double rtol = in->rtol > 0 ? in->rtol : 1e-12;
  const size_t nr = n * (d->schap ? 2 : 1) + 1;
  int st = cvode_setup(c, d, rtol);
  if (st) return st;
  int *rf = malloc(nr * sizeof *rf);
  if (!rf) return SETAE_ERR_NOMEM;
  double *Y = N_VGetArrayPointer(c->y);
  size_t next = 0;
  double t = 0;
  d->piece = 0;
  d->dq_on = s->t_m <= 0;
  /* the step at 0+ */
  if ((st = dref_sweep(d, kv[0]))) goto out;
  if ((st = dref_forces(d, Y, kv[0], 0))) goto out;
  if (s->t_m <= 0) {
    s->Q_m = dref_Q(d);
    candidate(d, 0, s->Q_m, 0);
  }
  d->reinit = 1;
  for (long loop = 0; loop < 100000000L; loop++) {
    /* the piece of t and the end of this integration */
    while (d->piece + 1 < nk && t >= kt[d->piece + 1]) d->piece++, d->reinit = 1;
    const double seg_end = d->piece + 1 < nk ? kt[d->piece + 1] : t_final;
    const double t_lim = fmin(seg_end, t_stop);
    const double delta = delta_at(d, t);
    if ((st = emit(d, Y, t, delta, &next, Qo, Po, 0))) goto out;
    if (t >= t_lim || (retract_only && t >= s->t_m && d->ns == 0)) break;
    if (d->reinit) {
      /* CVODE masks a root function that is exactly 0 at the (re)start and re-arms it, without a
       * report, once it is nonzero: a pillar at P_j = 0 exactly here that turns tensile would keep
       * a stale memory. So every attached pillar that is not tensile at the restart starts with
       * v_j = 0 (harmless: v_j enters the criterion only while P_j < 0, and each later turn to
       * tension is reported by its root and resets v_j again). */
      if (d->schap) {
        if ((st = dref_forces(d, Y, delta, 0))) goto out;
        for (size_t j = 0; j < n; j++)
          if (d->att[j] && !(d->P[j] < 0))
            for (size_t i = 0; i < d->m; i++) Y[d->nu + i * n + j] = 0;
      }
      long nst = 0;
      if (s->restarts) CVodeGetNumSteps(c->cv, &nst);
      s->steps += nst;
      if (CVodeReInit(c->cv, t, c->y) < 0 ||
          CVodeSetStopTime(c->cv, isfinite(t_lim) ? t_lim : DBL_MAX) < 0) {
        st = SETAE_ERR_SOLVER;
        goto out;
      }
      s->restarts++;
      d->reinit = 0;
    }
    /* the next output time, a piece's length or, on the tail, the time to retract by L */
    double tout = t_lim;
    if (next < in->n_times && in->times[next] < tout) tout = in->times[next];
    double chunk = isfinite(seg_end) ? seg_end - kt[d->piece] : d->L / fabs(setae_protocol_rate_on(pr, d->piece));
    if (!(chunk > 0) || !isfinite(chunk)) chunk = d->Tq;
    if (t + chunk < tout) tout = t + chunk;
    double tret = t;
    int flag = CVode(c->cv, tout, c->y, &tret, CV_NORMAL);
    if (flag < 0 || d->err) {
      st = SETAE_ERR_SOLVER;
      goto out;
    }
    t = tret;
    if (flag == CV_ROOT_RETURN) {
      if (CVodeGetRootInfo(c->cv, rf) < 0) {
        st = SETAE_ERR_SOLVER;
        goto out;
      }
      const double dl = delta_at(d, t);
      if ((st = dref_forces(d, Y, dl, 0))) goto out;
      const double Qb = dref_Q(d);
      int pillar = 0;
      for (size_t k = 0; k + 1 < nr; k++) pillar |= rf[k] != 0;
      candidate(d, t, Qb, pillar);
      if (pillar) {
        const size_t ns0 = d->ns;
        const int first = !isfinite(s->t_inc);
        if ((st = dref_resolve(d, t, Y, d->schap ? Y + d->nu : NULL, dl, rf, d->schap ? rf + n : NULL, 0))) goto out;
        if (first && isfinite(s->t_inc)) s->Q_inc = Qb;
        d->reinit = 1;
        if ((st = dref_forces(d, Y, dl, 0))) goto out;
        candidate(d, t, dref_Q(d), 1);
        if (ns0 && !d->ns && t >= s->t_m) s->t_end = t;
      }
    } else if (t >= seg_end) {
      /* a knot: Q is continuous there */
      if ((st = dref_forces(d, Y, delta_at(d, t), 0))) goto out;
      const double Qk = dref_Q(d);
      if (t >= s->t_m && !d->dq_on) {
        s->Q_m = Qk;
        d->dq_on = 1;
      }
      candidate(d, t, Qk, 0);
      d->reinit = 1;
    }
  }
  s->t_last = t;
  {
    long nst = 0;
    if (s->restarts) CVodeGetNumSteps(c->cv, &nst);
    s->steps += nst;
  }
  if (!isfinite(s->Q_m) && t >= s->t_m) s->Q_m = dref_Q(d);
  s->detached = d->ns == 0;
  if (d->ns) s->t_end = NAN;
  if ((st = dref_forces(d, Y, delta_at(d, t), 0))) goto out;
  candidate(d, t, dref_Q(d), 0);
  st = emit(d, Y, t, delta_at(d, t), &next, Qo, Po, 1);
out:
  free(rf);
  return st;
}

int setae_discrete_reference_run(const setae_discrete_reference *in,
                                 setae_discrete_reference_summary *out, double *Q, double *P) {
  setae_numerics_init();
  if (!out) return SETAE_ERR_INVALID;
  int st = check_input(in);
  if (st) return st;
  setae_discrete_reference_summary s = {0};
  s.t_m = setae_protocol_t_unload(in->protocol);
  s.Q_m = s.t_inc = s.Q_inc = s.t_pulloff = s.t_end = s.r_contact_max = NAN;
  s.Q_pulloff = NAN;
  dref d = {0};
  d.sum = &s;
  cvode_t c = {0};
  st = dref_init(&d, in);
  if (!st) st = run(&d, &c, Q, P);
  cvode_free(&c);
  dref_free(&d);
  if (!st) *out = s;
  return st;
}
