/* engine_impl.h: private layout of the discrete engine (setae/discrete.h): the problem (sites,
 * punch profile, compliance, material, protocol, law, scales; problem.c), the linear algebra on
 * the attached set (linsys.c), the results and the handle. The modules, every arrow pointing
 * down: engine.c (the public API, dispatch) -> the integrators (integrators.h: ida_engine.c,
 * recurrence.c, reduced.c) -> events.h (law criteria, avalanche rule, summary, result rows),
 * linsys.c, problem.c. */
#ifndef SETAE_DISCRETE_ENGINE_IMPL_H
#define SETAE_DISCRETE_ENGINE_IMPL_H

#include <stddef.h>

#include "setae/discrete.h"
#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/toeplitz.h"

/* ---- the problem ------------------------------------------------------------------------------ */

typedef struct {
  setae_lattice_sites *L;
  size_t n;
  const double *x, *y;
  double *f; /* punch profile f(x_j - x_p) [length]; +inf where the punch has no surface */
  double *r; /* |x_j - x_p| [length] */
  double f_min; /* min_j f_j */
  double c0;    /* diagonal compliance per unit E_inf* [1/length] */
  double E;     /* E_inf* [pressure] */
  double A_e;   /* cell area [length^2] */
  setae_backing_spec bk;
  setae_toeplitz *plan; /* products C x, FFT or dense */
  double *Cd;           /* the dense N x N matrix (row-major) on the dense path, else NULL */
  int dense;
  /* material: Phi(t) = 1 - sum h_i exp(-t/theta_i), rho = Phi(0) */
  size_t m;
  double rho;
  double *h, *theta;
  /* fast terms merged (problem.c, dproblem_init's merge_tol): the reduced material (NULL when
   * none), how many, the bound of their contribution (relative to d_s), and delta0(0+) */
  setae_material *mat_red;
  size_t n_merged;
  double merge_bound, d_jump;
  /* protocol and law */
  setae_protocol *prot;
  setae_control control;
  int shr; /* step-hold-retract */
  double t_hold, V;
  double t_unload; /* setae_protocol_t_unload */
  double t_run_end; /* the end of the run: table end, t_stop, or +inf (SHR: until detached) */
  setae_adhesion_law law;
  double dl_max, P_c;
  /* issue 20, strength statistics (setae_scene_set_strength): the criterion constant of each
   * pillar, the law's scale (P_c; dl_max under slp) times its sample s_j; NULL when the strengths
   * are uniform (every pillar has the scale itself: dproblem_crit). crit_min, crit_max: the
   * extremes over the patch (the scale itself when uniform). */
  double *crit;
  double crit_min, crit_max;
  /* scales */
  double d_s; /* length: the largest |delta0| of a displacement protocol, else from Q */
  double P_s; /* force: E d_s / c0 */
  double t_s; /* time: the shortest of theta_i and the protocol's knot spacing */
  /* issue 18: the patch centre's distance from the punch centre (0 for a patch around a site at
   * x_p) [length]; the sum of |C| over the patch's index offsets (>= every row sum of |C|)
   * [1/length]; the retraction cap of a step-hold-retract run without t_stop, t_unload +
   * 100 L_cap/V (NaN otherwise; problem.c) */
  double c_off, c_sum, t_cap, L_cap;
  int c_neg; /* 1 when a compliance entry is negative (c_sum is then the table's sum of |C|) */
  /* issue 20: explicit sites ([foundation] sites = FILE.csv): sites = 1; off_lattice = 1 when they
   * are not on the lattice (the dense path on the explicit matrix); c0j the per-pillar c0 (NULL:
   * c0 for every pillar; the plan carries D = c0j - c0, setae_toeplitz_set_diagonal); strength
   * the per-pillar multiplier of the law's scale (P_c for pc and schapery, dl_max for slp; NULL:
   * 1 for every pillar), P_c,j = strength[j] P_c */
  int sites, off_lattice;
  double *c0j;
  double *strength;
} dproblem;

/* The criterion constant of pillar j: its critical force P_c,j (laws pc, schapery) or its
 * critical elongation dl_max,j (slp). The one place a criterion reads the strength. */
static inline double dproblem_crit(const dproblem *pb, size_t j) {
  return pb->crit ? pb->crit[j] : pb->law == SETAE_ADHESION_SLP ? pb->dl_max : pb->P_c;
}

/* Builds the problem of a scene on the patch of the given radius (> 0). linalg: DENSE or FFT
 * (AUTO resolved by the caller). msg gets a one-line reason on failure. */
int dproblem_init(dproblem *pb, const setae_scene *scene, double radius,
                  setae_discrete_linalg linalg, double merge_tol, int around_punch, char *msg,
                  size_t msglen); /* around_punch: the patch around the site nearest x_p */
void dproblem_free(dproblem *pb);
/* Issue 20: 1 when the scene's explicit sites are not on its lattice (the dense path), 0 when they
 * are or when the scene has none, a negative status when they cannot be laid out. */
int dproblem_sites_off_lattice(const setae_scene *scene);
/* Sites within this many spacings of the lattice (anchored at the first site) are on it. */
#define DPROBLEM_SITES_TOL 1e-6

/* The patch radius the engine chooses when the scene gives none: the reach of the punch at the
 * largest approach, times 1.2, plus 2 spacings; laid out around the lattice site nearest the
 * punch centre (see README). */
double dproblem_auto_radius(const setae_scene *scene);

/* The scales of a scene before any patch (the estimate, engine.c): d_s, the punch's reach at the
 * largest approach, and the shortest time scale t_s (with every Prony term). NaN when unknown. */
void dproblem_scales(const setae_scene *scene, double *d_s, double *reach, double *t_s);

/* Protocol value (delta0 or Q) at t on the piece that holds t (piece k given). */
double dproblem_value(const dproblem *pb, size_t k, double t);
double dproblem_rate(const dproblem *pb, size_t k);

/* ---- the linear algebra on the attached set -------------------------------------------------- */

typedef struct {
  dproblem *pb;
  size_t n;
  unsigned char *att; /* the current attached mask */
  size_t *idx;        /* attached indices */
  size_t ns;
  long version;       /* bumped by dls_set_active */
  /* dense: the Cholesky factor of C_SS in the leading ns x ns of fac (ld = n) */
  double *fac;
  long fac_version;
  /* C_SS^{-1} 1_S (full length, 0 off S), valid for ones_version */
  double *ones;
  long ones_version;
  /* FFT: SUNDIALS PCG on the masked operator (M C M + I - M) */
  void *pcg;  /* SUNLinearSolver */
  void *sunctx;
  void *vx, *vb; /* N_Vector */
  double *work, *work2;
  double pcg_tol; /* relative residual of the inner solves */
  /* the PCG preconditioner: T. Chan's optimal circulant of C on the index box (P x Q) */
  void *pc_fwd, *pc_inv; /* fftw_plan */
  double *pc_grid, *pc_lam;
  double *pc_scale; /* sqrt(c0/c0_j) per pillar with per-pillar c0 (C = T + D), else NULL */
  void *pc_spec; /* fftw_complex */
  size_t pc_P, pc_Q;
  long pc_i0, pc_j0;
  int precond; /* 1 when the preconditioner is in use */
  long solves, krylov_iters, products;
  char msg[200];
  /* FFT path, issue 18 item 11: with refine set, dls_solve adds one correction solve on the true
   * residual (iterative refinement) and leaves in err_max the largest correction, a measured
   * bound on the error of the unrefined solve (0 on the dense path and without refine) */
  int refine;
  double err_max;
  double *xsave;
} dlinsys;

int dls_init(dlinsys *ls, dproblem *pb, void *sunctx);
void dls_free(dlinsys *ls);
/* Sets the attached set from a mask (copied). */
int dls_set_active(dlinsys *ls, const unsigned char *att);
/* y = C x (full length; one product). */
int dls_product(dlinsys *ls, const double *x, double *y);
/* Solves C_SS x_S = b_S for the current set: b and x are full length (values off S ignored in b,
 * set to 0 in x). x may equal b. */
int dls_solve(dlinsys *ls, const double *b, double *x);
/* C_SS^{-1} 1_S (cached per set), full length. */
int dls_ones(dlinsys *ls, const double **y);
/* dls_solve from the initial guess in x (PCG warm start; the dense path solves directly). */
int dls_solve_warm(dlinsys *ls, const double *b, double *x);

/* ---- results ---------------------------------------------------------------------------------- */

typedef struct {
  setae_discrete_row *rows;
  size_t nrows, caprows;
  setae_pillar_row *prow;
  size_t nprow, capprow;
  setae_discrete_summary S;
  /* the detachment events (dres_av_begin / dres_avalanche, events.c), and the event instant's
   * force and attached set before it (av_before: n entries, events.c's scratch) */
  setae_discrete_avalanche *av;
  size_t nav, capav;
  double av_Qb;
  unsigned char *av_before;
  size_t *av_idx, *av_par;
  size_t av_calls; /* dres_avalanche calls since dres_av_alloc (the first: the contact at 0+) */
} dresults;

/* ---- the engine ------------------------------------------------------------------------------- */

struct dstate_view;

/* Issue 22: the state of the array between two runs (a cycle's start or end): every pillar's
 * internal variables u (m n, term-major u[i n + j]), Schapery's memories v (m n; NULL unless the
 * law is schapery) and its state (setae_pillar_state; ATTACHED ones are on the punch). */
typedef struct {
  size_t n, m;
  double *u, *v;
  unsigned char *state;
} dcstate;
int dcstate_alloc(dcstate *s, size_t n, size_t m, int schap);
void dcstate_free(dcstate *s);
int dcstate_copy(dcstate *dst, const dcstate *src);

struct setae_discrete {
  setae_scene *scene;
  double rtol;
  setae_discrete_method method;
  setae_discrete_linalg linalg;
  double steps_per_scale;
  long max_steps;
  int event_rows;
  double *t_out;
  size_t n_out;
  int explicit_out;
  double *t_pil;
  size_t n_pil;
  double radius;
  int radius_auto;
  dproblem pb;
  int have_pb;
  dresults res;
  int ran;
  int no_merge; /* 1: run with every Prony term (the merge's a-posteriori check failed) */
  char msg[320];
  /* verification hook (tests; NULL otherwise): called by the IDA and reduced integrators after
   * every resolved instant (the contact at 0+, each event; IDA also each breakpoint) with the
   * consistent state */
  void (*state_hook)(void *ud, const struct dstate_view *s);
  void *state_hook_data;
  /* issue 22 (cycles.c): the reduced integrator starts from cyc_start (NULL: the virgin state)
   * and leaves its end state in cyc_end (NULL: not kept); keep_pb: run_once keeps the problem of
   * the previous pass (the same patch and protocol); the per-cycle summaries of the last run */
  const dcstate *cyc_start;
  dcstate *cyc_end;
  int keep_pb;
  setae_discrete_cycle *cyc;
  size_t ncyc;
  double *steady_x; /* the last converged steady state (setae_discrete_steady_state) */
};

/* One pass of the engine on the patch of radius d->radius (engine.c), for cycles.c. */
int dengine_run_once(setae_discrete *d, const double *t_out, size_t n_out);
/* The run of a cyclic protocol (cycles.c), called by setae_discrete_run. */
int dcycles_run(setae_discrete *d);

/* The consistent state the hook sees. P, w (tip displacements C W / E_inf*) and att have n
 * entries; the punch surface over pillar j is at delta - pb->f[j]. tol_P [force] and tol_w
 * [length] are the switch tolerances of this state (the measured accuracy of its solve): the
 * engine guarantees, under law none, P_j >= -tol_P on attached pillars and
 * w_j >= delta - f_j - tol_w on free ones. */
typedef struct dstate_view {
  double t, delta;
  size_t n;
  const double *P, *w;
  const unsigned char *att;
  double tol_P, tol_w;
  const dproblem *pb;
} dstate_view;

#endif
