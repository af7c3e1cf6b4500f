/* engine.c: the discrete engine's handle (setae/discrete.h): options, the choice of integrator
 * and linear algebra, the automatic patch, the results. It dispatches to the integrators
 * (integrators.h) and calls nothing they call back: what they share is in events.h. */
#define _POSIX_C_SOURCE 200809L /* sysconf */
#include <fftw3.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "discrete/engine_impl.h"
#include "discrete/events.h"
#include "discrete/integrators.h"
#include "scene/scene_impl.h"
#include "setae/error.h"
#include "util/fault.h"
#include "util/grid.h"
#include "util/numerics.h"
#include "setae/lattice.h"

/* AUTO runs the reduced engine (issue 19: faster than IDA on the benchmark scene, equal to it at
 * rtol 1e-11 to <= 1e-9 under displacement and force control); IDA, the full-coupling reference,
 * was faster than the recurrence at every accuracy measured, and it reaches tight tolerances
 * that the second-order recurrence needs very many steps for. */

/* The FFT sizes of the compliance product (toeplitz.c tz_fft_size: the smallest EVEN 2^a 3^b 5^c
 * >= n, 1 for n = 1) and of the circulant preconditioner (linsys.c good_size: the smallest
 * 2^a 3^b 5^c >= n), as those files choose them. */
static double smooth_size(double n, int even) {
  if (!(n >= 1) || !(n <= 1e15)) return n;
  for (double m = ceil(n);; m++) {
    double r = m;
    while (fmod(r, 2) == 0) r /= 2;
    while (fmod(r, 3) == 0) r /= 3;
    while (fmod(r, 5) == 0) r /= 5;
    if (r == 1 && (!even || fmod(m, 2) == 0 || m == 1)) return m;
  }
}

/* The index box of the patch of radius (setae/lattice.h's sites; the same box for a patch around
 * an off-axis punch): an upper bound of its sides ni x nj. Square: |i|, |j| <= r/s; hexagonal:
 * |j| <= 2 r/(sqrt(3) s), |i| <= |i + j/2| + |j|/2 <= 2 r/(sqrt(3) s) (at j = -r/(sqrt(3) s)). */
static void box_sides(setae_lattice type, double spacing, double radius, double *ni, double *nj) {
  double r = radius / spacing * (1 + 16 * DBL_EPSILON);
  double h = type == SETAE_LATTICE_SQUARE ? floor(r) : floor(2 * r / sqrt(3.0)) + 1;
  *ni = *nj = 2 * h + 1;
}

/* The memory of a run on n pillars [bytes] (issue 18; setae_discrete_estimate, memory_check).
 * The reduced engine's is counted from its allocations (issue 19), in bytes, for m = nt Prony
 * terms, n_v = 1 + schap (Schapery's memory doubles the local states and the root functions) and
 * the index box ni x nj of the patch (table ti x tj = (2 ni - 1)(2 nj - 1)):
 *   problem.c:  the lattice (i, j, x, y) and f, r: 48 n; the kernel table 8 ti tj; while it is
 *               set up, also its two copies tl, tt (16 ti tj) and toeplitz.c's box offsets (8 n);
 *   toeplitz.c: FFT: the site offsets 8 n, the input and output rows xg, yg (8 ni Q each: the
 *               pruned product) and spec, ghat (16 P (Q/2 + 1) each), P x Q = tz_fft_size(ti) x
 *               tz_fft_size(tj), and while it is set up the kernel's grid (8 P Q); dense: C (8 n^2)
 *               and its copy x (8 n); problem.c's dense C again (8 n^2);
 *   linsys.c:   the mask (n), idx, ones, work, work2 (32 n); dense: the Cholesky factor (8 n^2);
 *               FFT: xsave, the vectors x, b (24 n), PCG's 4 vectors r, p, z, Ap (32 n), the
 *               preconditioner's grid (8 P' Q'), spectrum (16 P' (Q'/2 + 1)) and eigenvalues
 *               (8 P' (Q'/2 + 1)), P' x Q' = good_size(ni) x good_size(nj);
 *   reduced.c:  per root function (n n_v + 1: rinfo, gv, g0, gm, g1, cand) 52; per local unknown
 *               (m n n_v: y, ym, y1, ys) 32; the basis Wq, its tips Gt and u0 (24 m n); Wz, Wy,
 *               Zt, Yt, P, W, t1, t2, Wr (72 n); 7 masks (7 n);
 *   engine.c:   the pillar snapshots asked for (48 n bytes each, 96 n with the doubling growth of
 *               their array; measured 75 n);
 *   fixed:      2 MB (FFTW's plans, SUNDIALS' context, the heap's slack: measured 1.5 MB at
 *               N = 5e3).
 * The peak is the larger of the set-up's (the problem with the table's copies) and the run's (the
 * problem, the linear algebra and the engine's arrays); measured against the peak RSS in
 * tests/test_discrete_memory.c. The result rows (O(events)) are not counted.
 * For IDA (per pillar, in doubles): ~20 vectors of its n (m (1 + schap) + 1) unknowns (6 history
 * arrays, the error weights, predictors, residual and work vectors, and the engine's y, y',
 * tolerances, id), or the recurrence's 4 state copies; then the engine's ~12 work arrays, the
 * lattice (4 words), and the FFT grids (~4.5 doubles on a (2 s^-1 box)^2 grid, about 72 per
 * pillar) or, dense, the matrices above (3 n doubles per pillar). */
static double run_bytes(setae_discrete_method m, setae_discrete_linalg la, double n, double nt,
                        int schap, int force, double ni, double nj, double npil) {
  int dense = la != SETAE_DISCRETE_LINALG_FFT;
  if (m == SETAE_DISCRETE_REDUCED) {
    double nv = schap ? 2 : 1, ti = 2 * ni - 1, tj = 2 * nj - 1;
    double prob = 48 * n + 8 * ti * tj, setup = 16 * ti * tj + 8 * n, lin = 33 * n;
    if (dense) {
      prob += 16 * n * n + 8 * n;
      lin += 8 * n * n;
    } else {
      double P = smooth_size(ti, 1), Q = smooth_size(tj, 1);
      double Pp = smooth_size(ni, 0), Qp = smooth_size(nj, 0);
      prob += 8 * n + 16 * ni * Q + 32 * P * (floor(Q / 2) + 1);
      setup += 8 * P * Q; /* the kernel's grid, transformed once while the problem is set up */
      lin += 56 * n + 8 * Pp * Qp + 24 * Pp * (floor(Qp / 2) + 1);
    }
    double eng = 52 * (n * nv + 1) + 32 * nt * n * nv + 24 * nt * n + 79 * n + 96 * n * npil;
    return 2e6 + prob + fmax(setup, lin + eng);
  }
  double ps = nt * (schap ? 2 : 1), per;
  if (m == SETAE_DISCRETE_RECURRENCE) per = 4 * ps;
  else per = 20 * (ps + 1);
  per += 12 + 4 + (dense ? 3 * n : 4.5 * 16);
  return 8.0 * (n * per + (force ? 20 : 0));
}

/* AUTO as run_once resolves it (dreduced_applies): the reduced engine under displacement and force
 * control where it takes the material, else IDA. */
static setae_discrete_method method_of(setae_discrete_method m, const setae_scene *scene) {
  if (m != SETAE_DISCRETE_AUTO) return m;
  const setae_material *mat = setae_scene_material(scene);
  return dreduced_applies(setae_material_nterms(mat), setae_material_h(mat),
                          setae_material_theta(mat), NULL, 0)
             ? SETAE_DISCRETE_REDUCED
             : SETAE_DISCRETE_IDA;
}
static setae_discrete_linalg linalg_of(setae_discrete_linalg l, double est) {
  if (l != SETAE_DISCRETE_LINALG_AUTO) return l;
  return est > SETAE_DISCRETE_DENSE_CROSSOVER ? SETAE_DISCRETE_LINALG_FFT
                                              : SETAE_DISCRETE_LINALG_DENSE;
}

/* The run's memory (run_bytes) on the patch of radius with the integrator m (AUTO resolved as
 * the run resolves it) and the linear algebra la, npil pillar snapshots. */
static double scene_bytes(const setae_scene *scene, double radius, setae_discrete_method m,
                          setae_discrete_linalg la, double npil, double *est_out) {
  setae_discrete_array da;
  if (setae_scene_discrete(scene, &da) != SETAE_OK) return NAN;
  double est = setae_lattice_count_estimate(da.array.lattice, da.array.spacing, radius), ni, nj;
  box_sides(da.array.lattice, da.array.spacing, radius, &ni, &nj);
  if (est_out) *est_out = est;
  return run_bytes(method_of(m, scene), linalg_of(la, est), est,
                   (double)setae_material_nterms(setae_scene_material(scene)),
                   setae_scene_adhesion(scene) == SETAE_ADHESION_SCHAPERY,
                   setae_protocol_control(setae_scene_protocol(scene)) == SETAE_CONTROL_FORCE, ni,
                   nj, npil);
}

/* Refused when the run's memory (run_bytes) is over the machine's physical memory, before
 * anything is allocated: at create with the default integrator and linear algebra, and again at
 * each pass with those chosen (dense, reduced) and the pillar snapshots asked for. */
static int memory_check(const setae_scene *scene, double radius, setae_discrete_method m,
                        setae_discrete_linalg la, double npil, char *msg, size_t msglen) {
  double est = NAN, need = scene_bytes(scene, radius, m, la, npil, &est);
  if (isnan(need)) return SETAE_ERR_INVALID;
  la = linalg_of(la, est);
  long pages = sysconf(_SC_PHYS_PAGES), psize = sysconf(_SC_PAGESIZE);
  double have = pages > 0 && psize > 0 ? (double)pages * (double)psize : INFINITY;
  const char *lim = getenv("SETAE_DISCRETE_MEMORY_LIMIT"); /* tests: a smaller machine [bytes] */
  if (lim && atof(lim) > 0) have = fmin(have, atof(lim));
  if (need > have) {
    snprintf(msg, msglen,
             "the patch of radius %.6g would need about %.3g pillars and %.3g GB%s%s (this "
             "machine has %.3g GB): give a smaller [foundation] radius or a larger spacing",
             radius, est, need / 1e9,
             la == SETAE_DISCRETE_LINALG_DENSE ? " with the dense linear algebra" : "",
             method_of(m, scene) == SETAE_DISCRETE_REDUCED ? " in the reduced engine" : "",
             have / 1e9);
    return SETAE_ERR_INVALID;
  }
  return SETAE_OK;
}

int setae_discrete_create(const setae_scene *scene, setae_discrete **out, char *msg,
                          size_t msglen) {
  char buf[320];
  if (!msg) {
    msg = buf;
    msglen = sizeof buf;
  }
  setae_numerics_init();
  if (!out || !scene) {
    snprintf(msg, msglen, "NULL scene or handle");
    return SETAE_ERR_INVALID;
  }
  *out = NULL;
  int st = setae_scene_check(scene, msg, msglen);
  if (st != SETAE_OK) return st;
  setae_discrete_array da;
  if (setae_scene_discrete(scene, &da) != SETAE_OK) {
    snprintf(msg, msglen, "the scene's foundation is not discrete ([foundation] type = discrete)");
    return SETAE_ERR_INVALID;
  }
  setae_discrete *d = setae_calloc(1, sizeof *d);
  if (!d) return SETAE_ERR_NOMEM;
  d->scene = setae_scene_clone(scene);
  if (!d->scene) {
    free(d);
    return SETAE_ERR_NOMEM;
  }
  d->rtol = setae_scene_rtol(scene);
  d->method = SETAE_DISCRETE_AUTO;
  d->linalg = SETAE_DISCRETE_LINALG_AUTO;
  d->steps_per_scale = 20;
  d->max_steps = 200000; /* a run of 1e5 pillars takes ~2e3 steps; a law that never lets go
                           * (P_c = 1e20) fails here in seconds, not minutes */
  d->event_rows = 1;
  d->radius = da.radius;
  d->radius_auto = isnan(da.radius);
  if (d->radius_auto) d->radius = dproblem_auto_radius(scene);
  if (!(d->radius > 0) || !isfinite(d->radius)) {
    snprintf(msg, msglen, "no patch radius could be chosen (give [foundation] radius)");
    setae_discrete_free(&d);
    return SETAE_ERR_INVALID;
  }
  double est = setae_lattice_count_estimate(da.array.lattice, da.array.spacing, d->radius);
  if (!(est <= SETAE_LATTICE_N_MAX)) {
    snprintf(msg, msglen,
             "the patch of radius %.6g would need about %.3g pillars (at most %d fit): give a "
             "smaller [foundation] radius or a larger spacing",
             d->radius, est, SETAE_LATTICE_N_MAX);
    setae_discrete_free(&d);
    return SETAE_ERR_INVALID;
  }
  st = memory_check(scene, d->radius, d->method, d->linalg, 0, msg, msglen);
  if (st != SETAE_OK) {
    setae_discrete_free(&d);
    return st;
  }
  *out = d;
  return SETAE_OK;
}

int setae_discrete_estimate(const setae_discrete *d, setae_discrete_cost *c) {
  if (!d || !c) return SETAE_ERR_INVALID;
  memset(c, 0, sizeof *c);
  const setae_scene *sc = d->scene;
  setae_discrete_array da;
  if (setae_scene_discrete(sc, &da) != SETAE_OK) return SETAE_ERR_INVALID;
  const setae_material *mat = setae_scene_material(sc);
  const setae_protocol *p = setae_scene_protocol(sc);
  double s = da.array.spacing, c0 = NAN;
  double n = setae_lattice_count_estimate(da.array.lattice, s, d->radius);
  c->method = method_of(d->method, sc);
  c->linalg = linalg_of(d->linalg, n);
  double nt = (double)setae_material_nterms(mat);
  int schap = setae_scene_adhesion(sc) == SETAE_ADHESION_SCHAPERY;
  int force = setae_protocol_control(p) == SETAE_CONTROL_FORCE;
  c->pillars = n;
  c->unknowns = n * (nt * (schap ? 2 : 1) + 1) + (force ? 1 : 0);
  c->bytes = scene_bytes(sc, d->radius, d->method, d->linalg, (double)d->n_pil, NULL);
  double d_s, reach, t_s;
  dproblem_scales(sc, &d_s, &reach, &t_s);
  setae_compliance_c0(&da.array, &c0);
  /* the end of the run: the table's or t_stop, else the retraction's L/V after t_unload with the
   * diagonal compliance only (a lower bound of problem.c's L_cap) */
  double tf = setae_protocol_t_final(p), ts = setae_scene_t_stop(sc);
  double T = isnan(ts) ? tf : fmin(tf, ts);
  if (!isfinite(T)) {
    setae_adhesion_law law = setae_scene_adhesion(sc);
    double L = d_s + (law == SETAE_ADHESION_SLP ? setae_scene_dl_max(sc) : 0.0);
    if ((law == SETAE_ADHESION_PC || law == SETAE_ADHESION_SCHAPERY) && setae_scene_P_c(sc) > 0)
      L += setae_scene_P_c(sc) * c0 / (da.array.E_inf * setae_material_rho(mat));
    T = setae_protocol_t_unload(p) + L / setae_protocol_retract_speed(p);
  }
  c->t_end = T;
  if (c->method == SETAE_DISCRETE_RECURRENCE) {
    c->steps = ceil(T * d->steps_per_scale / t_s);
  } else {
    double rings = fmin(d->radius, reach) / s + 1;
    double knots = (double)setae_protocol_nknots(p);
    c->steps = (knots + 2 * rings + log10(1 + T / t_s)) * 10 * (1 + 0.5 * log10(1 / d->rtol));
  }
  if (setae_protocol_is_cyclic(p)) { /* issue 22: every cycle costs about as much as one */
    double nc = (double)setae_protocol_cycles(p);
    c->steps *= nc;
    c->t_end *= nc;
  }
  c->pillar_steps = c->pillars * c->steps;
  c->over_work = !(c->pillar_steps <= SETAE_DISCRETE_WORK_WARN);
  c->over_memory = !(c->bytes <= SETAE_DISCRETE_MEMORY_WARN);
  long pages = sysconf(_SC_PHYS_PAGES), psize = sysconf(_SC_PAGESIZE);
  c->bytes_limit = pages > 0 && psize > 0 ? (double)pages * (double)psize : INFINITY;
  return SETAE_OK;
}

void setae_discrete_free(setae_discrete **pd) {
  if (!pd || !*pd) return;
  setae_discrete *d = *pd;
  setae_scene_free(&d->scene);
  free(d->t_out);
  free(d->t_pil);
  if (d->have_pb) dproblem_free(&d->pb);
  dres_free(&d->res);
  free(d->cyc);
  free(d->steady_x);
  free(d);
  *pd = NULL;
}

int setae_discrete_set_rtol(setae_discrete *d, double rtol) {
  if (!d || !(rtol >= 1e-14 && rtol <= 1e-2)) return SETAE_ERR_INVALID;
  d->rtol = rtol;
  return SETAE_OK;
}
int setae_discrete_set_method(setae_discrete *d, setae_discrete_method m) {
  if (!d || (m != SETAE_DISCRETE_AUTO && m != SETAE_DISCRETE_IDA && m != SETAE_DISCRETE_RECURRENCE &&
             m != SETAE_DISCRETE_REDUCED))
    return SETAE_ERR_INVALID;
  d->method = m;
  return SETAE_OK;
}
int setae_discrete_fft_threads(int k) {
  if (k < 1 || k > 64) return SETAE_ERR_INVALID;
  return setae_numerics_fft_threads(k) == 0 ? SETAE_OK : SETAE_ERR_NOMEM;
}

int setae_discrete_fft_wisdom_load(const char *path) {
  if (!path) return SETAE_ERR_INVALID;
  setae_numerics_threads_init();
  FILE *f = fopen(path, "r");
  if (!f) return SETAE_ERR_IO;
  setae_fftw_lock();
  int ok = fftw_import_wisdom_from_file(f);
  setae_fftw_unlock();
  int bad = ferror(f);
  fclose(f);
  return bad ? SETAE_ERR_IO : ok ? SETAE_OK : SETAE_ERR_PARSE;
}

char *setae_discrete_fft_wisdom_text(void) {
  if (setae_fault_fire(SETAE_FAULT_ALLOC)) return NULL;
  setae_fftw_lock();
  char *w = fftw_export_wisdom_to_string();
  setae_fftw_unlock();
  return w;
}

int setae_discrete_set_linalg(setae_discrete *d, setae_discrete_linalg l) {
  if (!d || (l != SETAE_DISCRETE_LINALG_AUTO && l != SETAE_DISCRETE_LINALG_DENSE &&
             l != SETAE_DISCRETE_LINALG_FFT))
    return SETAE_ERR_INVALID;
  d->linalg = l;
  return SETAE_OK;
}
int setae_discrete_set_steps_per_scale(setae_discrete *d, double k) {
  if (!d || !(k >= 1 && k <= 1e9)) return SETAE_ERR_INVALID;
  d->steps_per_scale = k;
  return SETAE_OK;
}
int setae_discrete_set_max_steps(setae_discrete *d, long max_steps) {
  if (!d || max_steps < 1) return SETAE_ERR_INVALID;
  d->max_steps = max_steps;
  return SETAE_OK;
}
int setae_discrete_set_event_rows(setae_discrete *d, int on) {
  if (!d) return SETAE_ERR_INVALID;
  d->event_rows = on != 0;
  return SETAE_OK;
}

static int copy_times(size_t n, const double t[], double **dst, size_t *dn) {
  for (size_t k = 0; k < n; k++)
    if (!isfinite(t[k]) || t[k] < 0 || (k && t[k] < t[k - 1])) return SETAE_ERR_INVALID;
  double *c = NULL;
  if (n) {
    c = setae_malloc(n * sizeof *c);
    if (!c) return SETAE_ERR_NOMEM;
    memcpy(c, t, n * sizeof *c);
  }
  free(*dst);
  *dst = c;
  *dn = n;
  return SETAE_OK;
}

int setae_discrete_set_output_times(setae_discrete *d, size_t n, const double t[]) {
  if (!d || (n && !t)) return SETAE_ERR_INVALID;
  int st = copy_times(n, t, &d->t_out, &d->n_out);
  if (st == SETAE_OK) d->explicit_out = 1;
  return st;
}
int setae_discrete_set_pillar_times(setae_discrete *d, size_t n, const double t[]) {
  if (!d || (n && !t)) return SETAE_ERR_INVALID;
  return copy_times(n, t, &d->t_pil, &d->n_pil);
}

/* The jump at 0+ of the merged terms, in closed form (problem.c, merge_fast): on the attached set
 * of 0+, until it first changes (t_c), every force of the full material is the reduced material's
 * times Psi(t)/Psi_red(t), to the rate part of the bound; free tips are unchanged (W = Phi * dP
 * is the material-free G on a fixed set). Returns 1 when what the jump leaves after t_c,
 * sum g_i |delta0(0+)| e^{-t_c/tau_i} / d_s over the merged terms, with the rate bound, exceeds
 * the budget: then the run must be made with every term. */
static int merge_correct(setae_discrete *d, double merge_tol) {
  dproblem *pb = &d->pb;
  dresults *r = &d->res;
  if (!pb->mat_red) return 0;
  const setae_material *full = setae_scene_material(d->scene), *red = pb->mat_red;
  /* the first change of the set: the first row with another count, or the first detachment */
  size_t kc = r->nrows;
  for (size_t k = 1; k < r->nrows; k++)
    if (r->rows[k].n_attached != r->rows[0].n_attached) {
      kc = k;
      break;
    }
  double t_c = kc < r->nrows ? r->rows[kc - 1].t : INFINITY; /* the last time known unchanged */
  if (r->nrows == 0) t_c = 0;
  if (!isnan(r->S.t_inc)) t_c = fmin(t_c, r->S.t_inc);
  size_t nf = setae_material_nterms(full), nr = setae_material_nterms(red);
  const double *g = setae_material_g(full), *tau = setae_material_tau(full);
  double left = 0;
  for (size_t i = nr; i < nf; i++)
    left += g[i] * pb->d_jump * (isfinite(t_c) ? exp(-t_c / tau[i]) : 0.0) / pb->d_s;
  if (!(pb->merge_bound + left <= merge_tol)) return 1;
  for (size_t k = 0; k < kc; k++) {
    double t = r->rows[k].t;
    r->rows[k].Q *= setae_material_relaxation(full, t) / setae_material_relaxation(red, t);
  }
  double t_end = kc < r->nrows ? r->rows[kc].t : INFINITY;
  for (size_t k = 0; k < r->nav; k++) /* the force before the first change, as its row's */
    if (kc > 0 && r->av[k].t <= r->rows[kc - 1].t)
      r->av[k].Q_before *= setae_material_relaxation(full, r->av[k].t) /
                           setae_material_relaxation(red, r->av[k].t);
  for (size_t k = 0; k < r->nprow; k++)
    if (r->prow[k].t < t_end)
      r->prow[k].P *= setae_material_relaxation(full, r->prow[k].t) /
                      setae_material_relaxation(red, r->prow[k].t);
  setae_discrete_summary *S = &r->S;
  if (S->t_m < t_end) S->Q_m *= setae_material_relaxation(full, S->t_m) /
                                setae_material_relaxation(red, S->t_m);
  if (S->t_pulloff < t_end)
    S->Q_pulloff *= setae_material_relaxation(full, S->t_pulloff) /
                    setae_material_relaxation(red, S->t_pulloff);
  S->terms_merged = pb->n_merged;
  S->merge_bound = pb->merge_bound + left;
  return 0;
}

/* The retraction cap (problem.c): a step-hold-retract run without t_stop ends at t_cap =
 * t_unload + 100 L_cap/V at the latest. Refused before any step where that is not a finite
 * time. (Without a finite end IDA's stop time was +inf and a retraction with P_c = 1e20 crept to
 * IDA_TOO_MUCH_WORK at t = 7.7e10 in 2e5 steps; with the cap it detaches at t = 3.4e21 in 458
 * steps: validation/README.) */
static int cap_check(setae_discrete *d) {
  const dproblem *pb = &d->pb;
  if (!pb->shr || isfinite(pb->t_run_end)) return SETAE_OK;
  snprintf(d->msg, sizeof d->msg,
           "the retraction has no finite end: t_unload + 100 L/V = %.3g (L = delta_max + dl_max "
           "(slp) + P_c max_j sum_k|C_jk|/(E_inf* rho) = %.3g, [protocol] V = %.3g): give "
           "[output] t_stop, or lower [adhesion] P_c or dl_max",
           pb->t_cap, pb->L_cap, pb->V);
  return SETAE_ERR_UNSUPPORTED;
}

/* One pass on the patch of radius d->radius. */
static int run_once(setae_discrete *d, const double *t_out, size_t n_out) {
  int keep = d->keep_pb && d->have_pb; /* issue 22: the next cycle on the same problem */
  if (d->have_pb && !keep) dproblem_free(&d->pb);
  if (!keep) d->have_pb = 0;
  dres_free(&d->res);
  setae_discrete_array da;
  setae_scene_discrete(d->scene, &da);
  double est = setae_lattice_count_estimate(da.array.lattice, da.array.spacing, d->radius);
  setae_discrete_method m = d->method;

  setae_discrete_linalg la = d->linalg;
  if (la == SETAE_DISCRETE_LINALG_AUTO)
    la = est > SETAE_DISCRETE_DENSE_CROSSOVER ? SETAE_DISCRETE_LINALG_FFT
                                              : SETAE_DISCRETE_LINALG_DENSE;
  int off = dproblem_sites_off_lattice(d->scene); /* issue 20: off-lattice sites are dense */
  if (off == 1) la = SETAE_DISCRETE_LINALG_DENSE;
  size_t nsites = 0;
  if (off == 1 && setae_scene_sites(d->scene, &nsites, NULL, NULL, NULL, NULL) == SETAE_OK &&
      nsites > SETAE_TOEPLITZ_DENSE_MAX) {
    snprintf(d->msg, sizeof d->msg,
             "[foundation] sites: the %zu sites are not on the lattice (within %.0e spacings of "
             "the lattice through the first site), so they need the dense linear algebra, which "
             "holds at most %u pillars",
             nsites, DPROBLEM_SITES_TOL, SETAE_TOEPLITZ_DENSE_MAX);
    return SETAE_ERR_UNSUPPORTED;
  }
  double merge_tol = d->no_merge ? 0.0 : 0.1 * d->rtol;
  int st = SETAE_OK;
  if (!keep) {
    st = memory_check(d->scene, d->radius, m, la, (double)d->n_pil, d->msg, sizeof d->msg);
    if (st != SETAE_OK) return st;
    st = dproblem_init(&d->pb, d->scene, d->radius, la, merge_tol, d->radius_auto, d->msg,
                       sizeof d->msg);
    if (st != SETAE_OK) return st;
    d->have_pb = 1;
  }
  st = cap_check(d);
  if (st != SETAE_OK) return st;
  if (d->pb.control == SETAE_CONTROL_DISPLACEMENT && isfinite(d->pb.f_min)) {
    /* does the punch reach any pillar? */
    size_t nk = setae_protocol_nknots(d->pb.prot);
    const double *v = setae_protocol_knot_values(d->pb.prot);
    double vmax = -INFINITY;
    for (size_t k = 0; k < nk; k++) vmax = fmax(vmax, v[k]);
    if (!(vmax >= d->pb.f_min)) {
      snprintf(d->msg, sizeof d->msg,
               "no pillar touches the punch: its largest approach delta0 = %.6g stays below the "
               "nearest pillar tip (f = %.6g under the punch)",
               vmax, d->pb.f_min);
      return SETAE_ERR_INVALID;
    }
  }
  if (!isfinite(d->pb.f_min)) {
    snprintf(d->msg, sizeof d->msg,
             "no pillar lies under the punch (no pillar of the %zu in the patch of radius %.6g "
             "is covered by the flat punch)",
             d->pb.n, d->radius);
    return SETAE_ERR_INVALID;
  }
  /* AUTO: the reduced engine, under displacement and force control (faster than IDA, equal to it
   * at rtol 1e-11 to <= 1e-9: validation/README issue 19) */
  char note[200] = "";
  if (m == SETAE_DISCRETE_AUTO) {
    char why[160];
    if (dreduced_applies(d->pb.m, d->pb.h, d->pb.theta, why, sizeof why)) {
      m = SETAE_DISCRETE_REDUCED;
    } else {
      m = SETAE_DISCRETE_IDA;
      snprintf(note, sizeof note, "IDA, not the reduced engine: %s", why);
    }
  }
  dsum_reset(&d->res.S);
  memcpy(d->res.S.method_note, note, sizeof note);
  if (dres_av_alloc(&d->res, d->pb.n) != SETAE_OK) {
    snprintf(d->msg, sizeof d->msg, "out of memory for the events of %zu pillars", d->pb.n);
    return SETAE_ERR_NOMEM;
  }
  st = m == SETAE_DISCRETE_IDA       ? dsolve_ida(d, t_out, n_out)
       : m == SETAE_DISCRETE_REDUCED ? dsolve_reduced(d, t_out, n_out)
                                     : dsolve_recurrence(d, t_out, n_out);
  /* an allocation that failed in the events' rows (events.c) has no message of its own */
  if (st == SETAE_ERR_NOMEM && !d->msg[0])
    snprintf(d->msg, sizeof d->msg, "out of memory for %zu pillars", d->pb.n);
  d->res.S.method = m;
  d->res.S.linalg = d->pb.dense ? SETAE_DISCRETE_LINALG_DENSE : SETAE_DISCRETE_LINALG_FFT;
  d->res.S.radius = d->radius;
  d->res.S.radius_auto = d->radius_auto;
  d->res.S.n_pillars = d->pb.n;
  /* distances from the patch centre: at most r_touch_max + c_off (the punch is c_off from it) */
  /* a rectangle is the whole sample (issue 20): its edge is the array's, not a patch's */
  long rnx = 0, rny = 0;
  int rect = setae_scene_rectangle(d->scene, &rnx, &rny) == SETAE_OK || d->pb.sites;
  d->res.S.patch_limited =
      !rect && d->res.S.r_touch_max + d->pb.c_off > d->radius - da.array.spacing;
  d->res.S.t_cap = d->pb.t_cap;
  d->res.S.capped = st == SETAE_OK && !d->res.S.detached && isfinite(d->pb.t_cap) &&
                    d->res.S.t_last >= d->pb.t_cap;
  if (st == SETAE_OK && merge_correct(d, merge_tol)) { /* again, with every term */
    d->no_merge = 1;
    st = run_once(d, t_out, n_out);
    d->no_merge = 0;
  }
  return st;
}

/* The absolute clock (issue 18): IDA's time t carries a rounding of DBL_EPSILON t, so delta0(t)
 * on a piece of rate r is known only to DBL_EPSILON t |r|. Against the largest approach d_s that
 * must stay below 0.05 rtol, or the error test sees the noise (measured on a 61-pillar retraction
 * at t = 10: runs at 0.022 rtol, IDA_TOO_MUCH_WORK at 0.22 rtol). Refused before any step. */
static int clock_check(setae_discrete *d) {
  const setae_protocol *p = setae_scene_protocol(d->scene);
  if (setae_protocol_control(p) != SETAE_CONTROL_DISPLACEMENT) return SETAE_OK;
  size_t nk = setae_protocol_nknots(p);
  const double *tk = setae_protocol_knot_times(p), *vk = setae_protocol_knot_values(p);
  double ds = 0;
  for (size_t k = 0; k < nk; k++) ds = fmax(ds, fabs(vk[k]));
  if (!(ds > 0)) return SETAE_OK;
  for (size_t k = 0; k < nk; k++) {
    /* the piece after knot k ends at the next knot; the tail of step-hold-retract at the
     * retraction's own scale ds/V after t_hold */
    double r = fabs(setae_protocol_rate_on(p, k));
    if (!(r > 0)) continue;
    double t_hi = k + 1 < nk ? tk[k + 1] : tk[k] + ds / r;
    double noise = DBL_EPSILON * t_hi * r / ds;
    if (noise > 0.05 * d->rtol) {
      snprintf(d->msg, sizeof d->msg,
               "the protocol's rate %.3g at t = %.3g moves delta0 by %.3g of its largest value "
               "%.3g within one rounding of the time (DBL_EPSILON t), above 0.05 rtol = %.3g, "
               "which the absolute clock cannot resolve: slow the retraction ([protocol] V), "
               "shorten the times before it, or raise rtol",
               r, tk[k], noise, ds, 0.05 * d->rtol);
      return SETAE_ERR_UNSUPPORTED;
    }
  }
  return SETAE_OK;
}

int dengine_run_once(setae_discrete *d, const double *t_out, size_t n_out) {
  return run_once(d, t_out, n_out);
}

int setae_discrete_run(setae_discrete *d) {
  if (!d) return SETAE_ERR_INVALID;
  setae_numerics_init();
  d->ran = 0;
  d->msg[0] = '\0'; /* a failure's message is this run's, never an earlier run's */
  int cst = clock_check(d);
  if (cst != SETAE_OK) return cst;
  free(d->cyc);
  d->cyc = NULL;
  d->ncyc = 0;
  if (setae_protocol_is_cyclic(setae_scene_protocol(d->scene))) { /* issue 22: cycles.c */
    int cs = dcycles_run(d);
    d->ran = cs == SETAE_OK;
    return cs;
  }
  setae_discrete_array da;
  setae_scene_discrete(d->scene, &da);
  double s = da.array.spacing;
  /* the output times: explicit, or n equally spaced on [0, t_last] (t_last from a first pass
   * when the run has no known end) */
  size_t n = d->explicit_out ? d->n_out : setae_scene_output_n(d->scene);
  double *grid = NULL;
  int st = SETAE_OK;
  /* the run's own end when it is finite (the table's end or t_stop), else NaN: from a first
   * pass without output (the same for every patch) */
  double tf = setae_protocol_t_final(setae_scene_protocol(d->scene));
  double ts = setae_scene_t_stop(d->scene);
  double t_end_known = isfinite(tf) ? (isnan(ts) ? tf : fmin(tf, ts)) : ts;
  for (int attempt = 0; attempt < 4; attempt++) {
    if (!d->explicit_out && n) {
      double t_last = t_end_known;
      if (isnan(t_last)) {
        st = run_once(d, NULL, 0);
        if (st != SETAE_OK) break;
        t_last = d->res.S.t_last;
      }
      free(grid);
      grid = setae_malloc(n * sizeof *grid);
      if (!grid) {
        snprintf(d->msg, sizeof d->msg, "out of memory for %zu output times", n);
        st = SETAE_ERR_NOMEM;
        break;
      }
      for (size_t k = 0; k < n; k++) grid[k] = setae_grid_time(0, t_last, k, n); /* issue 21 */
    }
    st = d->explicit_out ? run_once(d, d->t_out, d->n_out) : run_once(d, grid, grid ? n : 0);
    if (st != SETAE_OK) break;
    /* an automatic patch must cover the contact with its margin: else enlarge and run again */
    if (!d->radius_auto || d->res.S.r_touch_max + d->pb.c_off <= d->radius - 2 * s) break;
    d->radius = 1.5 * (d->res.S.r_touch_max + d->pb.c_off) + 2 * s;
    if (attempt == 3) {
      snprintf(d->msg, sizeof d->msg,
               "the automatic patch did not cover the contact after 4 attempts (radius %.6g)",
               d->radius);
      st = SETAE_ERR_SOLVER;
    }
  }
  free(grid);
  if (st == SETAE_OK) {
    if (d->res.S.n_contact_max == 0) {
      snprintf(d->msg, sizeof d->msg,
               "no pillar touches the punch: the punch never reaches a pillar tip (closest "
               "pillar at f = %.6g below the punch apex; the largest approach is %.6g)",
               d->pb.f_min, d->pb.d_s);
      return SETAE_ERR_INVALID;
    }
    d->ran = 1;
  }
  return st;
}

const char *setae_discrete_message(const setae_discrete *d) { return d ? d->msg : ""; }
const setae_discrete_summary *setae_discrete_get_summary(const setae_discrete *d) {
  return d && d->ran ? &d->res.S : NULL;
}
size_t setae_discrete_nrows(const setae_discrete *d) { return d && d->ran ? d->res.nrows : 0; }
const setae_discrete_row *setae_discrete_rows(const setae_discrete *d) {
  return d && d->ran ? d->res.rows : NULL;
}

const char *setae_discrete_rows_phase(const setae_discrete_row rows[], size_t n, int force,
                                      size_t k) {
  if (!rows || k >= n) return NULL;
  if (rows[k].n_attached == 0) {
    int was = 0; /* a pillar attached at an earlier row */
    for (size_t i = 0; i < k && !was; i++) was = rows[i].n_attached > 0;
    if (was) return "detached";
  }
  size_t j = k + 1, i = k; /* the prescribed value's change from row i to row j */
  while (j < n && !(rows[j].t > rows[k].t)) j++;
  if (j == n) { /* the last time: from the row before it */
    j = k;
    i = k;
    while (i > 0 && !(rows[i].t < rows[k].t)) i--;
    if (!(rows[i].t < rows[k].t)) return "hold"; /* one time only */
  }
  double a = force ? rows[i].Q : rows[i].delta, b = force ? rows[j].Q : rows[j].delta;
  if ((isnan(a) || isnan(b)) && i == k) { /* no delta0 ahead (nothing attached under force
                                           * control): from the row before */
    j = k;
    while (i > 0 && !(rows[i].t < rows[k].t)) i--;
    a = force ? rows[i].Q : rows[i].delta;
    b = force ? rows[j].Q : rows[j].delta;
  }
  return b > a ? "loading" : b < a ? "unloading" : "hold";
}

const char *setae_discrete_row_phase(const setae_discrete *d, size_t k) {
  if (!d || !d->ran) return NULL;
  int force = setae_protocol_control(setae_scene_protocol(d->scene)) == SETAE_CONTROL_FORCE;
  return setae_discrete_rows_phase(d->res.rows, d->res.nrows, force, k);
}
size_t setae_discrete_npillar_rows(const setae_discrete *d) {
  return d && d->ran ? d->res.nprow : 0;
}
const setae_pillar_row *setae_discrete_pillar_rows(const setae_discrete *d) {
  return d && d->ran ? d->res.prow : NULL;
}
const setae_discrete_avalanche *setae_discrete_avalanches(const setae_discrete *d, size_t *n) {
  if (n) *n = d && d->ran ? d->res.nav : 0;
  return d && d->ran ? d->res.av : NULL;
}
const setae_lattice_sites *setae_discrete_sites(const setae_discrete *d) {
  return d && d->have_pb ? d->pb.L : NULL;
}

const setae_discrete_cycle *setae_discrete_cycles(const setae_discrete *d, size_t *n) {
  if (n) *n = d && d->ran ? d->ncyc : 0;
  return d && d->ran ? d->cyc : NULL;
}
