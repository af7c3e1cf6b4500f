/* problem.c: the discrete engine's problem (engine_impl.h): sites of the patch, the punch profile
 * at each pillar, the compliance plan, the creep terms, the protocol, the law and the scales. */
#include <math.h>
#include <stdint.h>

#define DP_PI 3.14159265358979323846
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include "discrete/engine_impl.h"
#include "setae/error.h"
#include "setae/lattice.h"
#include "setae/material.h"
#include "setae/scene.h"
#include "util/fault.h"
#include "util/scale.h"

/* The depth that a force Q > 0 makes on the relaxed, uncoupled array (the homogenized Winkler
 * foundation k = E_inf* / (c0 A_e)) under the punch: Q = k int (delta - f) dA over f < delta, in closed
 * form per shape. Used for the scales and the automatic patch only. */
static double force_depth(const setae_punch *pu, double k, double Q) {
  if (!(Q > 0)) return 0;
  switch (pu->shape) {
  case SETAE_PUNCH_SPHERE: /* Q = pi k R delta^2 */
    return sqrt(Q / (DP_PI * k * pu->R));
  case SETAE_PUNCH_FLAT: /* Q = pi k radius_p^2 delta */
    return Q / (DP_PI * k * pu->radius_p * pu->radius_p);
  case SETAE_PUNCH_CONE: { /* Q = pi k delta^3 tan^2(alpha) / 3 */
    double ta = tan(pu->half_angle);
    return cbrt(3 * Q / (DP_PI * k * ta * ta));
  }
  case SETAE_PUNCH_POWER: { /* Q = pi k n/(n+2) (n R^(n-1))^(2/n) delta^(1 + 2/n) */
    double n = pu->n;
    double c = DP_PI * k * n / (n + 2) * pow(n * pow(pu->R, n - 1), 2 / n);
    return pow(Q / c, 1 / (1 + 2 / n));
  }
  }
  return NAN;
}

/* The largest approach of the protocol [length]. */
static double largest_depth(const setae_scene *scene, double c0, double A_e, double E) {
  const setae_protocol *p = setae_scene_protocol(scene);
  size_t nk = setae_protocol_nknots(p);
  const double *v = setae_protocol_knot_values(p);
  double vmax = 0;
  for (size_t k = 0; k < nk; k++)
    if (v[k] > vmax) vmax = v[k];
  if (setae_protocol_control(p) == SETAE_CONTROL_DISPLACEMENT) return vmax;
  setae_punch pu;
  if (setae_scene_punch(scene, &pu) != SETAE_OK) return NAN;
  return force_depth(&pu, E / (c0 * A_e), vmax);
}

static double cell_area(setae_lattice t, double s) {
  return t == SETAE_LATTICE_HEXAGONAL ? 0.5 * sqrt(3.0) * s * s : s * s;
}

double dproblem_auto_radius(const setae_scene *scene) {
  setae_discrete_array da;
  setae_punch pu;
  double c0;
  if (setae_scene_discrete(scene, &da) != SETAE_OK || setae_scene_punch(scene, &pu) != SETAE_OK ||
      setae_compliance_c0(&da.array, &c0) != SETAE_OK)
    return NAN;
  double s = da.array.spacing;
  double depth = largest_depth(scene, c0, cell_area(da.array.lattice, s), da.array.E_inf);
  double reach = setae_punch_reach(&pu, depth > 0 ? depth : 0);
  /* the automatic patch is laid out around the site nearest the punch's centre (dproblem_init,
   * around_punch), so the offset |x_p| adds nothing: the 2 spacings cover the distance to that
   * site (at most s/sqrt(2)) */
  return 1.2 * reach + 2 * s;
}

void dproblem_scales(const setae_scene *scene, double *d_s, double *reach, double *t_s) {
  setae_discrete_array da;
  setae_punch pu;
  double c0;
  *d_s = *reach = *t_s = NAN;
  if (setae_scene_discrete(scene, &da) != SETAE_OK || setae_scene_punch(scene, &pu) != SETAE_OK ||
      setae_compliance_c0(&da.array, &c0) != SETAE_OK)
    return;
  double depth = largest_depth(scene, c0, cell_area(da.array.lattice, da.array.spacing),
                               da.array.E_inf);
  *d_s = depth > 0 ? depth : 1;
  *reach = setae_punch_reach(&pu, depth > 0 ? depth : 0);
  const setae_material *mat = setae_scene_material(scene);
  const setae_protocol *p = setae_scene_protocol(scene);
  double ts = INFINITY;
  const double *th = setae_material_theta(mat);
  for (size_t i = 0; i < setae_material_nterms(mat); i++) ts = fmin(ts, th[i]);
  size_t nk = setae_protocol_nknots(p);
  const double *tk = setae_protocol_knot_times(p);
  for (size_t k = 1; k < nk; k++) ts = fmin(ts, tk[k] - tk[k - 1]);
  if (setae_protocol_is_step_hold_retract(p) || setae_protocol_cyclic_to_detachment(p))
    ts = fmin(ts, *d_s / setae_protocol_retract_speed(p));
  *t_s = isfinite(ts) && ts > 0 ? ts : 1;
}

double dproblem_value(const dproblem *pb, size_t k, double t) {
  return setae_protocol_value_on(pb->prot, k, t);
}
double dproblem_rate(const dproblem *pb, size_t k) { return setae_protocol_rate_on(pb->prot, k); }

/* ---- strength statistics (issue 20) ---------------------------------------------------------- */

/* murmur3's 32-bit finaliser: a bijection of the 32-bit words that mixes every bit. */
static uint32_t mix32(uint32_t x) {
  x ^= x >> 16;
  x *= 0x85ebca6bu;
  x ^= x >> 13;
  x *= 0xc2b2ae35u;
  x ^= x >> 16;
  return x;
}

/* The generator seed of the pillar at lattice index (i, j) under the scene's seed: a function of
 * (seed, i, j) only. The key i * 65537 + j (mod 2^32) is distinct for two sites whose index
 * difference is shorter than 65535 (the shortest nonzero (di, dj) with di 65537 + dj = 0 mod 2^32
 * is (65535, 1)), i.e. for any two pillars of a patch narrower than 65535 spacings; adding a hash
 * of the seed and mixing are bijections, so those pillars get distinct seeds too (but for the one
 * key that lands on 0, which GSL's mt19937 replaces by its default 4357). */
static unsigned long pillar_seed(unsigned long seed, long i, long j) {
  uint32_t key = (uint32_t)((uint64_t)i * 65537u + (uint64_t)j);
  uint32_t sh = mix32((uint32_t)(seed & 0xffffffffu) ^ 0x9e3779b9u);
  return (unsigned long)mix32(key + sh);
}

/* The unit sample of one pillar from its own generator r (just seeded): scene.h's laws. */
static double strength_sample(gsl_rng *r, setae_strength_law law, double shape) {
  switch (law) {
  case SETAE_STRENGTH_WEIBULL: return gsl_ran_weibull(r, 1.0, shape);
  case SETAE_STRENGTH_LOGNORMAL: {
    double s2 = log1p(shape * shape);
    return gsl_ran_lognormal(r, -0.5 * s2, sqrt(s2));
  }
  case SETAE_STRENGTH_NORMAL: {
    double x;
    do /* truncated at x > 0 by redrawing: at least half the draws are kept */
      x = 1 + gsl_ran_gaussian(r, shape);
    while (!(x > 0));
    return x;
  }
  case SETAE_STRENGTH_UNIFORM: break;
  }
  return 1;
}

/* pb->crit from the scene's strength law: pillar j's sample from GSL's mt19937 seeded by
 * pillar_seed(seed, i_j, j_j), one generator re-seeded per pillar, so the array does not depend
 * on the order in which pillars are visited, on the patch, nor on the thread or rank that builds
 * the problem. A criterion constant outside the scale range (a Weibull modulus so small that
 * the samples span more than 120 decades) is refused, naming the pillar. */
static int draw_strengths(dproblem *pb, const setae_scene *scene, char *msg, size_t msglen) {
  double shape;
  unsigned long seed;
  setae_strength_law law = setae_scene_strength(scene, &shape, &seed);
  double scale = pb->law == SETAE_ADHESION_SLP ? pb->dl_max : pb->P_c;
  pb->crit_min = pb->crit_max = scale;
  if (law == SETAE_STRENGTH_UNIFORM || pb->law == SETAE_ADHESION_NONE) return SETAE_OK;
  pb->crit = setae_malloc(pb->n * sizeof *pb->crit);
  gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
  if (!pb->crit || !r) {
    if (r) gsl_rng_free(r);
    snprintf(msg, msglen, "out of memory for the strengths of %zu pillars", pb->n);
    return SETAE_ERR_NOMEM;
  }
  const long *li = setae_lattice_i(pb->L), *lj = setae_lattice_j(pb->L);
  double lo = INFINITY, hi = -INFINITY;
  int st = SETAE_OK;
  for (size_t k = 0; k < pb->n; k++) {
    gsl_rng_set(r, pillar_seed(seed, li[k], lj[k]));
    double s = strength_sample(r, law, shape), c = scale * s;
    if (scale > 0 && !(c >= SETAE_SCALE_MIN && c <= SETAE_SCALE_MAX)) {
      snprintf(msg, msglen,
               "the strength of pillar (%ld, %ld), %s sample %.3g times the scale %.6g, lies "
               "outside [%g, %g]: the strength law spreads over too many decades (give a larger "
               "[adhesion] m or a smaller cv)",
               li[k], lj[k], setae_strength_law_name(law), s, scale, SETAE_SCALE_MIN,
               SETAE_SCALE_MAX);
      st = SETAE_ERR_INVALID;
      break;
    }
    pb->crit[k] = c;
    lo = fmin(lo, c);
    hi = fmax(hi, c);
  }
  gsl_rng_free(r);
  if (st == SETAE_OK) {
    pb->crit_min = lo;
    pb->crit_max = hi;
  }
  return st;
}

void dproblem_free(dproblem *pb) {
  if (!pb) return;
  setae_lattice_free(&pb->L);
  free(pb->f);
  free(pb->r);
  setae_toeplitz_free(&pb->plan);
  free(pb->Cd);
  free(pb->h);
  free(pb->theta);
  free(pb->c0j);
  free(pb->strength);
  setae_material_free(&pb->mat_red);
  setae_protocol_free(&pb->prot);
  free(pb->crit);
  memset(pb, 0, sizeof *pb);
}

/* The fast-term merge (issue 18), displacement control. Relaxation term i adds to every force,
 * in displacement units (P c0/E_inf*),
 *   g_i int e^{-(t-s)/tau_i} dw(s) <= g_i (tau_i r_max + |delta0(0+)| e^{-t/tau_i}),
 * w an attached tip (rate delta0', r_max the protocol's largest |rate|) and the jump at 0+ the only
 * jump of a protocol. The jump part is taken in closed form (engine.c: on a fixed set after 0+ the
 * forces are those of the reduced material times Psi(t)/Psi_red(t), to the rate part of the bound)
 * until the first change of the attached set t_c, and what it leaves after t_c,
 * g_i |delta0(0+)| e^{-t_c/tau_i}, is checked after the run (engine.c). So the terms merged are
 * those, from the fastest, whose rate bounds b_i = g_i tau_i r_max / d_s sum to <= merge_tol. */
static int merge_fast(dproblem *pb, const setae_material *mat, double merge_tol) {
  size_t n = setae_material_nterms(mat);
  if (!(merge_tol > 0) || n == 0 || pb->control != SETAE_CONTROL_DISPLACEMENT) return SETAE_OK;
  double r = 0;
  size_t nk = setae_protocol_nknots(pb->prot);
  for (size_t k = 0; k + 1 < nk; k++) r = fmax(r, fabs(setae_protocol_rate_on(pb->prot, k)));
  if (pb->shr) r = fmax(r, pb->V);
  double *b = setae_malloc(n * sizeof *b);
  if (!b) return SETAE_ERR_NOMEM;
  const double *g = setae_material_g(mat), *tau = setae_material_tau(mat);
  for (size_t i = 0; i < n; i++) b[i] = g[i] * tau[i] * r / pb->d_s;
  int st = setae_material_merge_fast(mat, b, merge_tol, 0, &pb->mat_red, &pb->n_merged,
                                     &pb->merge_bound);
  free(b);
  return st;
}

int dproblem_sites_off_lattice(const setae_scene *scene) {
  setae_discrete_array da;
  size_t n;
  const double *x, *y;
  if (setae_scene_discrete(scene, &da) != SETAE_OK ||
      setae_scene_sites(scene, &n, &x, &y, NULL, NULL) != SETAE_OK)
    return 0;
  setae_lattice_sites *L = NULL;
  int on = 0;
  int st = setae_lattice_create_sites(da.array.lattice, da.array.spacing, n, x, y,
                                      DPROBLEM_SITES_TOL, &L, &on);
  setae_lattice_free(&L);
  return st != SETAE_OK ? st : !on;
}

/* Issue 20: the compliance of off-lattice sites as an explicit dense matrix (C_kk = c0, C_kl the
 * backing's kernel at the centre distance), its plan, the row-sum bound c_sum and c_neg. */
static int offlattice_plan(dproblem *pb, char *msg, size_t msglen) {
  size_t n = pb->n;
  if (n > SETAE_TOEPLITZ_DENSE_MAX) {
    snprintf(msg, msglen,
             "the %zu sites are not on the lattice (within %.0e spacings of the lattice through "
             "the first site), so they need the dense linear algebra, which holds at most %u "
             "pillars: put the sites on the lattice or use fewer",
             n, DPROBLEM_SITES_TOL, SETAE_TOEPLITZ_DENSE_MAX);
    return SETAE_ERR_UNSUPPORTED;
  }
  if (n > SIZE_MAX / n / sizeof(double)) return SETAE_ERR_NOMEM;
  size_t np = n * (n - 1) / 2;
  double *C = setae_malloc(n * n * sizeof *C), *d = setae_malloc((np ? np : 1) * sizeof *d);
  if (!C || !d) {
    free(C);
    free(d);
    return SETAE_ERR_NOMEM;
  }
  size_t q = 0;
  for (size_t k = 0; k < n; k++)
    for (size_t l = 0; l < k; l++) d[q++] = hypot(pb->x[k] - pb->x[l], pb->y[k] - pb->y[l]);
  int st = setae_compliance_offdiag_array(&pb->bk, np, d, d);
  if (st == SETAE_OK) {
    q = 0;
    for (size_t k = 0; k < n; k++) {
      C[k * n + k] = pb->c0;
      for (size_t l = 0; l < k; l++) C[k * n + l] = C[l * n + k] = d[q++];
    }
    double mx = 0;
    for (size_t k = 0; k < n; k++) {
      double r = 0;
      for (size_t l = 0; l < n; l++) {
        r += fabs(C[k * n + l]);
        if (C[k * n + l] < 0) pb->c_neg = 1;
      }
      mx = fmax(mx, r);
    }
    pb->c_sum = mx;
    st = setae_toeplitz_create_matrix(n, C, &pb->plan);
  }
  free(C);
  free(d);
  if (st != SETAE_OK)
    snprintf(msg, msglen, "the compliance of %zu off-lattice sites could not be set up (%s)", n,
             setae_strerror(st));
  return st;
}

int dproblem_init(dproblem *pb, const setae_scene *scene, double radius,
                  setae_discrete_linalg linalg, double merge_tol, int around_punch, char *msg,
                  size_t msglen) {
  memset(pb, 0, sizeof *pb);
  setae_discrete_array da;
  setae_punch pu;
  int st = setae_scene_discrete(scene, &da);
  if (st == SETAE_OK) st = setae_scene_punch(scene, &pu);
  if (st != SETAE_OK) {
    snprintf(msg, msglen, "the scene has no discrete foundation or no punch");
    return SETAE_ERR_INVALID;
  }
  const setae_fibril_array *fa = &da.array;
  st = setae_compliance_c0(fa, &pb->c0);
  if (st != SETAE_OK) {
    snprintf(msg, msglen, "the pillar geometry gives no diagonal compliance c0");
    return st;
  }
  pb->E = fa->E_inf;
  pb->A_e = cell_area(fa->lattice, fa->spacing);
  pb->bk = da.backing;
  pb->bk.nu = fa->nu;
  double est = setae_lattice_count_estimate(fa->lattice, fa->spacing, radius);
  if (!(est <= SETAE_LATTICE_N_MAX)) {
    snprintf(msg, msglen,
             "the patch of radius %.6g would need about %.3g pillars (at most %d fit): give a "
             "smaller [foundation] radius or a larger spacing",
             radius, est, SETAE_LATTICE_N_MAX);
    return SETAE_ERR_INVALID;
  }
  if (around_punch &&
      !(fabs(pu.x0) <= SETAE_LATTICE_CENTRE_MAX * fa->spacing &&
        fabs(pu.y0) <= SETAE_LATTICE_CENTRE_MAX * fa->spacing)) {
    snprintf(msg, msglen,
             "the punch centre (x0, y0) = (%.6g, %.6g) is more than %.0e spacings from the "
             "origin, where the pillar positions lose their digits: move [punch] x0, y0 nearer "
             "the origin (the array is periodic)",
             pu.x0, pu.y0, SETAE_LATTICE_CENTRE_MAX);
    return SETAE_ERR_INVALID;
  }
  long rnx = 0, rny = 0;
  int rect = setae_scene_rectangle(scene, &rnx, &rny) == SETAE_OK; /* issue 20: a finite sample */
  size_t sn = 0;
  const double *sx = NULL, *sy = NULL, *sc0 = NULL, *sstr = NULL;
  pb->sites = setae_scene_sites(scene, &sn, &sx, &sy, &sc0, &sstr) == SETAE_OK;
  int on_lattice = 1;
  st = pb->sites ? setae_lattice_create_sites(fa->lattice, fa->spacing, sn, sx, sy,
                                              DPROBLEM_SITES_TOL, &pb->L, &on_lattice)
       : rect ? setae_lattice_create_rect(fa->lattice, fa->spacing, rnx, rny, &pb->L)
       : around_punch
           ? setae_lattice_create_around(fa->lattice, fa->spacing, radius, pu.x0, pu.y0, &pb->L)
           : setae_lattice_create(fa->lattice, fa->spacing, radius, &pb->L);
  if (st != SETAE_OK) {
    if (pb->sites)
      snprintf(msg, msglen, "the %zu sites could not be laid out (%s)", sn, setae_strerror(st));
    else if (rect)
      snprintf(msg, msglen, "the rectangle of %ld x %ld pillars could not be laid out (%s)", rnx,
               rny, setae_strerror(st));
    else
      snprintf(msg, msglen, "the patch of radius %.6g could not be laid out (%s)", radius,
               setae_strerror(st));
    return st;
  }
  size_t n = setae_lattice_n(pb->L);
  pb->n = n;
  pb->off_lattice = !on_lattice;
  pb->x = setae_lattice_x(pb->L);
  pb->y = setae_lattice_y(pb->L);
  pb->f = setae_malloc(n * sizeof *pb->f);
  pb->r = setae_malloc(n * sizeof *pb->r);
  if (!pb->f || !pb->r) goto nomem;
  pb->f_min = INFINITY;
  {
    /* the patch centre (the middle of the index box: the origin, or the site nearest the punch) */
    long i0, i1, j0, j1;
    setae_lattice_bounds(pb->L, &i0, &i1, &j0, &j1);
    double ic = 0.5 * (double)(i0 + i1), jc = 0.5 * (double)(j0 + j1);
    double xc = fa->lattice == SETAE_LATTICE_SQUARE ? ic * fa->spacing
                                                    : (ic + 0.5 * jc) * fa->spacing;
    double yc = jc * (fa->lattice == SETAE_LATTICE_SQUARE ? 1.0 : 0.5 * sqrt(3.0)) * fa->spacing;
    pb->c_off = rect ? hypot(pu.x0, pu.y0) /* a rectangle's centroid is the origin */
                     : hypot(xc - pu.x0, yc - pu.y0);
    if (pb->sites) { /* the sites' centroid */
      double mx = 0, my = 0;
      for (size_t j = 0; j < n; j++) {
        mx += pb->x[j];
        my += pb->y[j];
      }
      pb->c_off = hypot(mx / (double)n - pu.x0, my / (double)n - pu.y0);
    }
  }
  double tx = 0, ty = 0;
  setae_scene_punch_tilt(scene, &tx, &ty); /* issue 20: the face's slopes */
  for (size_t j = 0; j < n; j++) {
    pb->f[j] = setae_punch_profile(&pu, pb->x[j], pb->y[j]);
    if (isfinite(pb->f[j]) && (tx != 0 || ty != 0))
      pb->f[j] -= tx * (pb->x[j] - pu.x0) + ty * (pb->y[j] - pu.y0);
    pb->r[j] = hypot(pb->x[j] - pu.x0, pb->y[j] - pu.y0);
    if (pb->f[j] < pb->f_min) pb->f_min = pb->f[j];
  }

  if (pb->off_lattice) {
    pb->dense = 1; /* the only path off the lattice */
    st = offlattice_plan(pb, msg, msglen);
    if (st != SETAE_OK) {
      dproblem_free(pb);
      return st;
    }
    goto plan_made;
  }
  {
  /* the kernel table (dj-major from the lattice) transposed to the plan's di-major layout */
  long imin, imax, jmin, jmax;
  setae_lattice_bounds(pb->L, &imin, &imax, &jmin, &jmax);
  long di = imax - imin, dj = jmax - jmin;
  size_t ni = (size_t)(2 * di + 1), nj = (size_t)(2 * dj + 1);
  double *tl = setae_malloc(ni * nj * sizeof *tl), *tt = setae_malloc(ni * nj * sizeof *tt);
  if (!tl || !tt) {
    free(tl);
    free(tt);
    goto nomem;
  }
  st = setae_lattice_compliance_table(pb->L, pb->c0, &pb->bk, di, dj, tl);
  if (st == SETAE_OK) {
    /* the sum of |C| over every index offset of the patch: at least every row sum of |C|
     * (replaced below by the largest row sum itself when no entry is negative) */
    double cs = 0;
    for (size_t q = 0; q < ni * nj; q++) {
      cs += fabs(tl[q]);
      if (tl[q] < 0) pb->c_neg = 1;
    }
    pb->c_sum = cs;
    for (size_t b = 0; b < nj; b++)
      for (size_t a = 0; a < ni; a++) tt[a * nj + b] = tl[b * ni + a];
    setae_toeplitz_patch patch = {imin, imax, jmin, jmax, n, setae_lattice_i(pb->L),
                                  setae_lattice_j(pb->L)};
    pb->dense = linalg == SETAE_DISCRETE_LINALG_DENSE;
    /* FFTW_MEASURE above 4000 pillars: its planning (about a second at N = 1e4) pays for
     * itself in the tens of thousands of products of a run (N = 1e4 benchmark scene: 82 s with
     * ESTIMATE, 62 s with MEASURE) */
    unsigned fl = pb->dense ? SETAE_TOEPLITZ_DENSE
                  : n > 4000 ? SETAE_TOEPLITZ_MEASURE
                             : 0u;
    st = setae_toeplitz_create_table(&patch, tt, fl,
                                     &pb->plan);
  }
  free(tl);
  free(tt);
  if (st != SETAE_OK) {
    snprintf(msg, msglen, "the compliance of %zu pillars could not be set up (%s)", n,
             setae_strerror(st));
    dproblem_free(pb);
    return st;
  }
  }
plan_made:
  if (sc0) { /* issue 20: C = T + D, D = diag(c0_j - c0), added after each product */
    pb->c0j = setae_malloc(n * sizeof *pb->c0j);
    double *D = setae_malloc(n * sizeof *D);
    if (!pb->c0j || !D) {
      free(D);
      goto nomem;
    }
    double dmax = 0;
    for (size_t j = 0; j < n; j++) {
      pb->c0j[j] = sc0[j];
      D[j] = sc0[j] - pb->c0;
      dmax = fmax(dmax, D[j]);
    }
    st = setae_toeplitz_set_diagonal(pb->plan, D);
    free(D);
    if (st != SETAE_OK) goto nomem;
    pb->c_sum += dmax; /* the bound of the row sums of |T| grows by max D (>= 0) */
  }
  if (pb->dense) {
    if (n > SIZE_MAX / n / sizeof(double)) goto nomem;
    pb->Cd = setae_malloc(n * n * sizeof *pb->Cd);
    if (!pb->Cd) goto nomem;
    st = setae_toeplitz_dense_matrix(pb->plan, pb->Cd);
    if (st != SETAE_OK) {
      snprintf(msg, msglen, "the dense compliance of %zu pillars: %s", n, setae_strerror(st));
      dproblem_free(pb);
      return st;
    }
  }

  if (!pb->c_neg) { /* the largest row sum of C = |C|: one product with the ones */
    double *one = setae_malloc(n * sizeof *one), *cs = setae_malloc(n * sizeof *cs);
    if (!one || !cs) {
      free(one);
      free(cs);
      goto nomem;
    }
    for (size_t j = 0; j < n; j++) one[j] = 1;
    if (setae_toeplitz_apply(pb->plan, one, cs) == SETAE_OK) {
      double mx = 0;
      for (size_t j = 0; j < n; j++) mx = fmax(mx, cs[j]);
      if (mx > 0 && mx <= pb->c_sum) pb->c_sum = mx;
    }
    free(one);
    free(cs);
  }
  pb->prot = setae_protocol_clone(setae_scene_protocol(scene));
  if (!pb->prot) goto nomem;
  pb->control = setae_protocol_control(pb->prot);
  /* issue 22: a cycle that retracts to full detachment runs as a step-hold-retract does (from
   * its last knot at V until the last pillar leaves) */
  pb->shr = setae_protocol_is_step_hold_retract(pb->prot) ||
            setae_protocol_cyclic_to_detachment(pb->prot);
  pb->t_unload = setae_protocol_t_unload(pb->prot);
  if (pb->shr) {
    pb->t_hold = setae_protocol_knot_times(pb->prot)[setae_protocol_nknots(pb->prot) - 1];
    pb->V = setae_protocol_retract_speed(pb->prot);
  } else {
    pb->t_hold = NAN;
    pb->V = NAN;
  }
  double t_stop = setae_scene_t_stop(scene);
  pb->t_run_end = setae_protocol_t_final(pb->prot);
  if (!isnan(t_stop) && t_stop < pb->t_run_end) pb->t_run_end = t_stop;
  pb->law = setae_scene_adhesion(scene);
  pb->dl_max = setae_scene_dl_max(scene);
  pb->P_c = setae_scene_P_c(scene);
  if (sstr) { /* issue 20: the site file's per-pillar strengths (absolute), as the criteria's */
    double scale = pb->law == SETAE_ADHESION_SLP                                       ? pb->dl_max
                   : pb->law == SETAE_ADHESION_PC || pb->law == SETAE_ADHESION_SCHAPERY ? pb->P_c
                                                                                        : NAN;
    if (!(scale > 0 && isfinite(scale))) {
      snprintf(msg, msglen,
               "per-pillar strengths need law pc or schapery (P_c) or slp (dl_max > 0) as their "
               "scale");
      dproblem_free(pb);
      return SETAE_ERR_INVALID;
    }
    double shape;
    unsigned long seed;
    if (setae_scene_strength(scene, &shape, &seed) != SETAE_STRENGTH_UNIFORM) {
      snprintf(msg, msglen,
               "the pillars' strengths come from the site file's column or from [adhesion] "
               "strength, not both");
      dproblem_free(pb);
      return SETAE_ERR_INVALID;
    }
    pb->strength = setae_malloc(n * sizeof *pb->strength);
    pb->crit = setae_malloc(n * sizeof *pb->crit);
    if (!pb->strength || !pb->crit) goto nomem;
    pb->crit_min = INFINITY;
    pb->crit_max = -INFINITY;
    for (size_t j = 0; j < n; j++) {
      pb->strength[j] = sstr[j] / scale;
      pb->crit[j] = sstr[j];
      pb->crit_min = fmin(pb->crit_min, sstr[j]);
      pb->crit_max = fmax(pb->crit_max, sstr[j]);
    }
  } else {
    st = draw_strengths(pb, scene, msg, msglen);
    if (st != SETAE_OK) {
      dproblem_free(pb);
      return st;
    }
  }

  double depth = largest_depth(scene, pb->c0, pb->A_e, pb->E);
  pb->d_s = depth > 0 ? depth : 1;
  if (pb->control == SETAE_CONTROL_FORCE && pb->shr) /* retraction below the depth */
    pb->d_s = fmax(pb->d_s, depth);
  pb->P_s = pb->E * pb->d_s / pb->c0;
  pb->d_jump = fabs(setae_protocol_knot_values(pb->prot)[0]);
  const setae_material *mat = setae_scene_material(scene);
  st = merge_fast(pb, mat, merge_tol);
  if (st != SETAE_OK) {
    snprintf(msg, msglen, "the fast-term merge failed (%s)", setae_strerror(st));
    dproblem_free(pb);
    return st;
  }
  if (pb->mat_red) mat = pb->mat_red;
  pb->m = setae_material_nterms(mat);
  pb->rho = setae_material_rho(mat);
  if (pb->m) {
    pb->h = setae_malloc(pb->m * sizeof *pb->h);
    pb->theta = setae_malloc(pb->m * sizeof *pb->theta);
    if (!pb->h || !pb->theta) goto nomem;
    memcpy(pb->h, setae_material_h(mat), pb->m * sizeof *pb->h);
    memcpy(pb->theta, setae_material_theta(mat), pb->m * sizeof *pb->theta);
  }
  double ts = INFINITY;
  for (size_t i = 0; i < pb->m; i++) ts = fmin(ts, pb->theta[i]);
  size_t nk = setae_protocol_nknots(pb->prot);
  const double *tk = setae_protocol_knot_times(pb->prot);
  for (size_t k = 1; k < nk; k++) ts = fmin(ts, tk[k] - tk[k - 1]);
  if (pb->shr) ts = fmin(ts, pb->d_s / pb->V);
  pb->t_s = isfinite(ts) ? ts : 1;
  /* A step-hold-retract run without t_stop ends at full detachment, with a cap (as the
   * homogenized engine's, solver.c run_end): t_unload + 100 L/V, L the largest retraction that can
   * matter, delta_max + dl_max (slp) + P_c c_sum / (E_inf* rho) (pc, schapery: a pillar force
   * P_c/rho needs at most a tip displacement P_c (row sum of |C|) / (E_inf* rho), and c_sum bounds
   * every row sum). The run ends there with detached = no (engine.c checks that the absolute clock
   * resolves the retraction up to t_unload + L/V before any step). */
  pb->t_cap = pb->L_cap = NAN;
  if (!isfinite(pb->t_run_end) && pb->shr && pb->V > 0) {
    double rho_full = setae_material_rho(setae_scene_material(scene));
    double L = pb->d_s + (pb->law == SETAE_ADHESION_SLP && pb->dl_max > 0 ? pb->crit_max : 0.0);
    if ((pb->law == SETAE_ADHESION_PC || pb->law == SETAE_ADHESION_SCHAPERY) && pb->P_c > 0)
      L += pb->crit_max * pb->c_sum / (pb->E * rho_full); /* the strongest pillar */
    pb->L_cap = L;
    pb->t_cap = pb->t_unload + 100.0 * L / pb->V;
    if (isfinite(pb->t_cap)) pb->t_run_end = pb->t_cap;
  }
  return SETAE_OK;
nomem:
  snprintf(msg, msglen, "out of memory for %zu pillars", pb->n);
  dproblem_free(pb);
  return SETAE_ERR_NOMEM;
}
