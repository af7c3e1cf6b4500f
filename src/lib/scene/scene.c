/* scene.c: the scene container: deep copies of its parts, validation of each setter. */
#include "setae/scene.h"

#include <gsl/gsl_math.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "setae/error.h"
#include "setae/lattice.h"
#include "util/fault.h"
#include "util/scale.h"
#include "scene/scene_impl.h"

int setae_scene_create(setae_scene **out) {
  if (!out) return SETAE_ERR_INVALID;
  setae_scene *s = calloc(1, sizeof *s);
  if (!s) return SETAE_ERR_NOMEM;
  s->k_inf = NAN;
  s->R = NAN;
  s->punch = (setae_punch){SETAE_PUNCH_SPHERE, NAN, NAN, NAN, NAN, NAN, NAN};
  s->disc.radius = s->disc.backing.H = s->disc.backing.nu = NAN;
  s->dl_max = NAN;
  s->p_c = s->Gc = s->b_adh = s->chi = s->P_c = s->G_k = NAN;
  s->t_stop = NAN;
  s->n_out = 201;
  s->rtol = 1e-8;
  s->adhesion = SETAE_ADHESION_NONE;
  s->foundation = SETAE_FOUNDATION_WINKLER;
  s->strength = SETAE_STRENGTH_UNIFORM;
  s->strength_shape = NAN;
  *out = s;
  return SETAE_OK;
}

static void sites_free(setae_scene *s) {
  free(s->sites_x);
  free(s->sites_y);
  free(s->sites_c0);
  free(s->sites_str);
  s->sites_x = s->sites_y = s->sites_c0 = s->sites_str = NULL;
  s->sites_n = 0;
}

void setae_scene_free(setae_scene **s) {
  if (!s || !*s) return;
  sites_free(*s);
  setae_material_free(&(*s)->material);
  setae_protocol_free(&(*s)->protocol);
  free(*s);
  *s = NULL;
}

setae_scene *setae_scene_clone(const setae_scene *s) {
  setae_scene *c = malloc(sizeof *c);
  if (!c) return NULL;
  *c = *s;
  c->material = s->material ? setae_material_clone(s->material) : NULL;
  c->protocol = s->protocol ? setae_protocol_clone(s->protocol) : NULL;
  c->sites_x = c->sites_y = c->sites_c0 = c->sites_str = NULL;
  c->sites_n = 0;
  int sites_ok = !s->sites_n || setae_scene_set_sites(c, s->sites_n, s->sites_x, s->sites_y,
                                                      s->sites_c0, s->sites_str) == SETAE_OK;
  if ((s->material && !c->material) || (s->protocol && !c->protocol) || !sites_ok) {
    setae_scene_free(&c);
    return NULL;
  }
  return c;
}

int setae_scene_set_material(setae_scene *s, const setae_material *m) {
  if (!s || !m) return SETAE_ERR_INVALID;
  setae_material *c = setae_material_clone(m);
  if (!c) return SETAE_ERR_NOMEM;
  setae_material_free(&s->material);
  s->material = c;
  return SETAE_OK;
}

int setae_scene_set_winkler(setae_scene *s, double k_inf) {
  if (!s || !setae_in_scale(k_inf)) return SETAE_ERR_INVALID;
  s->foundation = SETAE_FOUNDATION_WINKLER;
  s->k_inf = k_inf;
  s->fib_geom_set = 0;
  return SETAE_OK;
}

/* The derived values of the pillar array f (eqs. 11, 12, 19, 23; scene.h) into *d: SETAE_OK, or
 * SETAE_ERR_INVALID for an input out of range or a k_inf = E_inf / c0bar outside the scale range. */
static int derive_array(const setae_fibril_array *f, setae_fibrillar_derived *d) {
  if (!f) return SETAE_ERR_INVALID;
  if (!(setae_in_scale(f->E_inf) && f->nu >= 0 && f->nu <= 0.5 && setae_in_scale(f->b) && setae_in_scale(f->l) &&
        setae_in_scale(f->spacing) && f->spacing > 2 * f->b))
    return SETAE_ERR_INVALID;
  if (f->lattice != SETAE_LATTICE_SQUARE && f->lattice != SETAE_LATTICE_HEXAGONAL)
    return SETAE_ERR_INVALID;
  if (!isnan(f->lambda_s) && !setae_in_scale(f->lambda_s)) return SETAE_ERR_INVALID;
  d->E_inf = f->E_inf;
  d->lambda_f = M_PI * f->b * f->b * (1 - f->nu * f->nu) / f->l;
  d->lambda_s = isnan(f->lambda_s) ? 2 * f->b : f->lambda_s;
  d->c0 = 1 / d->lambda_f + 1 / d->lambda_s;
  d->A_e = f->lattice == SETAE_LATTICE_SQUARE ? f->spacing * f->spacing
                                               : 0.5 * sqrt(3.0) * f->spacing * f->spacing;
  d->c0bar = d->c0 * d->A_e;
  d->k_inf = f->E_inf / d->c0bar;
  d->from_geometry = 1;
  if (!setae_in_scale(d->k_inf)) return SETAE_ERR_INVALID; /* each input in range, the ratio not */
  return SETAE_OK;
}

int setae_scene_set_fibrillar(setae_scene *s, const setae_fibril_array *f) {
  if (!s || !f) return SETAE_ERR_INVALID;
  setae_fibrillar_derived d;
  int rc = derive_array(f, &d);
  if (rc != SETAE_OK) return rc;
  s->foundation = SETAE_FOUNDATION_FIBRILLAR;
  s->fib = d;
  s->k_inf = d.k_inf;
  s->fib_geom = *f; /* issue 21 */
  s->fib_geom_set = 1;
  return SETAE_OK;
}

/* The array is validated as by setae_scene_set_fibrillar; the scene also keeps the derived values
 * (s->fib: A_e for P_c = p_c A_e) and the Winkler-equivalent k_inf = E_inf / c0bar of eq. 23. */
int setae_scene_set_discrete(setae_scene *s, const setae_discrete_array *d) {
  if (!s || !d) return SETAE_ERR_INVALID;
  setae_fibrillar_derived fd;
  int rc = derive_array(&d->array, &fd);
  if (rc != SETAE_OK) return rc;
  setae_discrete_array c = *d;
  switch (d->backing.type) {
  case SETAE_BACKING_NONE:
  case SETAE_BACKING_HALFSPACE: c.backing.H = c.backing.nu = NAN; break;
  case SETAE_BACKING_LAYER:
    if (!setae_in_scale(d->backing.H)) return SETAE_ERR_INVALID;
    c.backing.nu = d->array.nu;
    break;
  default: return SETAE_ERR_INVALID;
  }
  if (!isnan(d->radius) && !setae_in_scale(d->radius)) return SETAE_ERR_INVALID;
  s->foundation = SETAE_FOUNDATION_DISCRETE;
  s->fib_geom = d->array; /* issue 21 */
  s->fib_geom_set = 1;
  s->disc = c;
  s->fib = fd;
  s->k_inf = fd.k_inf;
  s->rect_nx = s->rect_ny = 0;
  sites_free(s);
  return SETAE_OK;
}

int setae_scene_set_rectangle(setae_scene *s, long nx, long ny) {
  if (!s) return SETAE_ERR_INVALID;
  if (s->foundation != SETAE_FOUNDATION_DISCRETE) return SETAE_ERR_STATE;
  if (nx < 1 || ny < 1 || (double)nx * (double)ny > 2e7) return SETAE_ERR_INVALID;
  sites_free(s);
  s->rect_nx = nx;
  s->rect_ny = ny;
  /* the disc of the same area: pi radius^2 / A_e = nx ny */
  s->disc.radius = sqrt((double)nx * (double)ny * s->fib.A_e / M_PI);
  return SETAE_OK;
}

int setae_scene_rectangle(const setae_scene *s, long *nx, long *ny) {
  if (!s || !nx || !ny) return SETAE_ERR_INVALID;
  if (s->foundation != SETAE_FOUNDATION_DISCRETE || s->rect_nx < 1) return SETAE_ERR_STATE;
  *nx = s->rect_nx;
  *ny = s->rect_ny;
  return SETAE_OK;
}

/* issue 20: explicit sites (scene.h) */
static double *copy_or_null(const double *v, size_t n, int *fail) {
  if (!v) return NULL;
  double *c = setae_malloc(n * sizeof *c);
  if (!c) {
    *fail = 1;
    return NULL;
  }
  memcpy(c, v, n * sizeof *c);
  return c;
}

int setae_scene_set_sites(setae_scene *s, size_t n, const double x[], const double y[],
                          const double c0[], const double strength[]) {
  if (!s) return SETAE_ERR_INVALID;
  if (s->foundation != SETAE_FOUNDATION_DISCRETE) return SETAE_ERR_STATE;
  if (!x || !y || n == 0 || n > SETAE_LATTICE_N_MAX) return SETAE_ERR_INVALID;
  double lim = SETAE_LATTICE_CENTRE_MAX * s->disc.array.spacing;
  for (size_t k = 0; k < n; k++) {
    if (!(fabs(x[k]) <= lim && fabs(y[k]) <= lim)) return SETAE_ERR_INVALID;
    if (c0 && !setae_in_scale(c0[k])) return SETAE_ERR_INVALID;
    if (strength && !setae_in_scale(strength[k])) return SETAE_ERR_INVALID;
  }
  size_t a = 0, b = 0;
  int close = setae_lattice_sites_close(n, x, y, 2 * s->disc.array.b, &a, &b);
  if (close != 0) return close < 0 ? close : SETAE_ERR_INVALID;
  int fail = 0;
  double *cx = copy_or_null(x, n, &fail), *cy = copy_or_null(y, n, &fail);
  double *cc = copy_or_null(c0, n, &fail), *cs = copy_or_null(strength, n, &fail);
  if (fail) {
    free(cx);
    free(cy);
    free(cc);
    free(cs);
    return SETAE_ERR_NOMEM;
  }
  sites_free(s);
  s->rect_nx = s->rect_ny = 0;
  s->sites_n = n;
  s->sites_x = cx;
  s->sites_y = cy;
  s->sites_c0 = cc;
  s->sites_str = cs;
  /* the disc of the same area, as for a rectangle: the count estimate pi radius^2 / A_e is n */
  s->disc.radius = sqrt((double)n * s->fib.A_e / M_PI);
  return SETAE_OK;
}

int setae_scene_sites(const setae_scene *s, size_t *n, const double **x, const double **y,
                      const double **c0, const double **strength) {
  if (!s || !n) return SETAE_ERR_INVALID;
  if (s->foundation != SETAE_FOUNDATION_DISCRETE || s->sites_n == 0) return SETAE_ERR_STATE;
  *n = s->sites_n;
  if (x) *x = s->sites_x;
  if (y) *y = s->sites_y;
  if (c0) *c0 = s->sites_c0;
  if (strength) *strength = s->sites_str;
  return SETAE_OK;
}

int setae_scene_discrete(const setae_scene *s, setae_discrete_array *out) {
  if (!s || !out || s->foundation != SETAE_FOUNDATION_DISCRETE) return SETAE_ERR_STATE;
  *out = s->disc;
  return SETAE_OK;
}

int setae_scene_set_fibrillar_c0bar(setae_scene *s, double E_inf, double c0bar) {
  if (!s || !setae_in_scale(E_inf) || !setae_in_scale(c0bar) || !setae_in_scale(E_inf / c0bar))
    return SETAE_ERR_INVALID;
  setae_fibrillar_derived d = {NAN, NAN, NAN, NAN, c0bar, E_inf / c0bar, E_inf, 0};
  s->foundation = SETAE_FOUNDATION_FIBRILLAR;
  s->fib = d;
  s->k_inf = d.k_inf;
  s->fib_geom_set = 0;
  return SETAE_OK;
}

int setae_scene_fibrillar(const setae_scene *s, setae_fibrillar_derived *out) {
  if (!s || !out || s->foundation != SETAE_FOUNDATION_FIBRILLAR) return SETAE_ERR_STATE;
  *out = s->fib;
  return SETAE_OK;
}

int setae_scene_set_sphere(setae_scene *s, double R) {
  if (!s || !setae_in_scale(R)) return SETAE_ERR_INVALID;
  s->punch = (setae_punch){SETAE_PUNCH_SPHERE, R, NAN, NAN, NAN, 0, 0};
  s->has_punch = 1;
  s->R = R;
  return SETAE_OK;
}

/* The used fields of p are checked and copied, the unused ones stored as NaN. */
int setae_scene_set_punch(setae_scene *s, const setae_punch *p) {
  if (!s || !p || !isfinite(p->x0) || !isfinite(p->y0) || !setae_in_scale0(p->x0) ||
      !setae_in_scale0(p->y0))
    return SETAE_ERR_INVALID;
  setae_punch c = {p->shape, NAN, NAN, NAN, NAN, p->x0, p->y0};
  switch (p->shape) {
  case SETAE_PUNCH_SPHERE:
    if (!setae_in_scale(p->R)) return SETAE_ERR_INVALID;
    c.R = p->R;
    break;
  case SETAE_PUNCH_FLAT:
    if (!setae_in_scale(p->radius_p)) return SETAE_ERR_INVALID;
    c.radius_p = p->radius_p;
    break;
  case SETAE_PUNCH_CONE:
    if (!(p->half_angle > 0 && p->half_angle < M_PI_2)) return SETAE_ERR_INVALID;
    c.half_angle = p->half_angle;
    break;
  case SETAE_PUNCH_POWER:
    if (!setae_in_scale(p->R) || !(p->n > 0 && isfinite(p->n))) return SETAE_ERR_INVALID;
    c.R = p->R;
    c.n = p->n;
    break;
  default: return SETAE_ERR_INVALID;
  }
  s->punch = c;
  s->has_punch = 1;
  s->R = c.R;
  return SETAE_OK;
}

int setae_scene_set_punch_tilt(setae_scene *s, double tilt_x, double tilt_y) {
  if (!s || !(fabs(tilt_x) <= SETAE_PUNCH_TILT_MAX) || !(fabs(tilt_y) <= SETAE_PUNCH_TILT_MAX))
    return SETAE_ERR_INVALID;
  s->tilt_x = tilt_x;
  s->tilt_y = tilt_y;
  return SETAE_OK;
}

int setae_scene_punch_tilt(const setae_scene *s, double *tilt_x, double *tilt_y) {
  if (!s || !tilt_x || !tilt_y) return SETAE_ERR_INVALID;
  *tilt_x = s->tilt_x;
  *tilt_y = s->tilt_y;
  return SETAE_OK;
}

int setae_scene_punch(const setae_scene *s, setae_punch *out) {
  if (!s || !out) return SETAE_ERR_INVALID;
  if (!s->has_punch) return SETAE_ERR_STATE;
  *out = s->punch;
  return SETAE_OK;
}

double setae_punch_profile(const setae_punch *p, double x, double y) {
  if (!p) return NAN;
  const double r = hypot(x - p->x0, y - p->y0);
  switch (p->shape) {
  case SETAE_PUNCH_SPHERE: return r * r / (2 * p->R);
  case SETAE_PUNCH_FLAT: return r <= p->radius_p ? 0.0 : INFINITY;
  case SETAE_PUNCH_CONE: return r / tan(p->half_angle);
  case SETAE_PUNCH_POWER: return p->R / p->n * pow(r / p->R, p->n); /* r^n/(n R^(n-1)) */
  }
  return NAN;
}

double setae_punch_reach(const setae_punch *p, double depth) {
  if (!p || !(depth >= 0)) return NAN;
  switch (p->shape) {
  case SETAE_PUNCH_SPHERE: return sqrt(2 * p->R * depth);
  case SETAE_PUNCH_FLAT: return p->radius_p;
  case SETAE_PUNCH_CONE: return depth * tan(p->half_angle);
  case SETAE_PUNCH_POWER: return p->R * pow(p->n * depth / p->R, 1 / p->n); /* (n R^(n-1) d)^(1/n) */
  }
  return NAN;
}

int setae_scene_set_protocol(setae_scene *s, const setae_protocol *p) {
  if (!s || !p) return SETAE_ERR_INVALID;
  setae_protocol *c = setae_protocol_clone(p);
  if (!c) return SETAE_ERR_NOMEM;
  setae_protocol_free(&s->protocol);
  s->protocol = c;
  return SETAE_OK;
}

static void clear_law(setae_scene *s) {
  s->dl_max = NAN;
  s->p_c = s->Gc = s->b_adh = s->chi = s->P_c = s->G_k = NAN;
}

int setae_scene_set_adhesion_none(setae_scene *s) {
  if (!s) return SETAE_ERR_INVALID;
  clear_law(s);
  s->adhesion = SETAE_ADHESION_NONE;
  return SETAE_OK;
}

int setae_scene_set_adhesion_pc(setae_scene *s, double p_c) {
  if (!s || !setae_in_scale(p_c)) return SETAE_ERR_INVALID;
  clear_law(s);
  s->adhesion = SETAE_ADHESION_PC;
  s->p_c = p_c;
  return SETAE_OK;
}

int setae_scene_set_adhesion_schapery(setae_scene *s, double p_c) {
  if (!s || !setae_in_scale(p_c)) return SETAE_ERR_INVALID;
  clear_law(s);
  s->adhesion = SETAE_ADHESION_SCHAPERY;
  s->p_c = p_c;
  return SETAE_OK;
}

int setae_scene_set_adhesion_schapery_gc(setae_scene *s, double Gc, double b, double chi) {
  if (!s || !setae_in_scale(Gc) || !setae_in_scale(b) || !setae_in_scale(chi)) return SETAE_ERR_INVALID;
  if (s->foundation != SETAE_FOUNDATION_FIBRILLAR) return SETAE_ERR_STATE;
  double pc = sqrt(b * s->fib.E_inf * Gc / chi); /* eq. 63 */
  if (!setae_in_scale(pc)) return SETAE_ERR_INVALID;
  clear_law(s);
  s->adhesion = SETAE_ADHESION_SCHAPERY;
  s->p_c = pc;
  s->Gc = Gc;
  s->b_adh = b;
  s->chi = chi;
  return SETAE_OK;
}

int setae_scene_set_adhesion_pc_force(setae_scene *s, double P_c) {
  if (!s || !setae_in_scale(P_c)) return SETAE_ERR_INVALID;
  clear_law(s);
  s->adhesion = SETAE_ADHESION_PC;
  s->P_c = P_c;
  return SETAE_OK;
}

int setae_scene_set_adhesion_schapery_force(setae_scene *s, double P_c) {
  if (!s || !setae_in_scale(P_c)) return SETAE_ERR_INVALID;
  clear_law(s);
  s->adhesion = SETAE_ADHESION_SCHAPERY;
  s->P_c = P_c;
  return SETAE_OK;
}

/* Kendall's critical force of a flat-ended pillar of radius b: P_c = sqrt(8 pi E_inf* G_c b^3). */
static double kendall_P_c(const setae_fibril_array *a, double G_c) {
  return sqrt(8 * M_PI * a->E_inf * G_c * a->b * a->b * a->b);
}

int setae_scene_set_adhesion_schapery_kendall(setae_scene *s, double G_c) {
  if (!s || !setae_in_scale(G_c)) return SETAE_ERR_INVALID;
  if (s->foundation != SETAE_FOUNDATION_DISCRETE) return SETAE_ERR_STATE;
  if (!setae_in_scale(kendall_P_c(&s->disc.array, G_c))) return SETAE_ERR_INVALID;
  clear_law(s);
  s->adhesion = SETAE_ADHESION_SCHAPERY;
  s->G_k = G_c;
  return SETAE_OK;
}

int setae_scene_set_adhesion_slp(setae_scene *s, double dl_max) {
  if (!s || !(dl_max == 0 || setae_in_scale(dl_max))) return SETAE_ERR_INVALID;
  clear_law(s);
  s->adhesion = SETAE_ADHESION_SLP;
  s->dl_max = dl_max;
  return SETAE_OK;
}

int setae_scene_set_strength(setae_scene *s, setae_strength_law law, double shape,
                             unsigned long seed) {
  if (!s || (double)seed > SETAE_STRENGTH_SEED_MAX) return SETAE_ERR_INVALID;
  switch (law) {
  case SETAE_STRENGTH_UNIFORM: shape = NAN; seed = 0; break;
  case SETAE_STRENGTH_WEIBULL:
    if (!(isfinite(shape) && shape > 0)) return SETAE_ERR_INVALID;
    break;
  case SETAE_STRENGTH_LOGNORMAL:
  case SETAE_STRENGTH_NORMAL:
    if (!(isfinite(shape) && shape >= 0)) return SETAE_ERR_INVALID;
    break;
  default: return SETAE_ERR_INVALID;
  }
  s->strength = law;
  s->strength_shape = shape;
  s->strength_seed = seed;
  return SETAE_OK;
}

setae_strength_law setae_scene_strength(const setae_scene *s, double *shape,
                                        unsigned long *seed) {
  if (shape) *shape = s ? s->strength_shape : NAN;
  if (seed) *seed = s ? s->strength_seed : 0;
  return s ? s->strength : SETAE_STRENGTH_UNIFORM;
}

const char *setae_strength_law_name(setae_strength_law law) {
  switch (law) {
  case SETAE_STRENGTH_UNIFORM: return "uniform";
  case SETAE_STRENGTH_WEIBULL: return "weibull";
  case SETAE_STRENGTH_LOGNORMAL: return "lognormal";
  case SETAE_STRENGTH_NORMAL: return "normal";
  }
  return "unknown";
}

int setae_scene_set_output(setae_scene *s, size_t n, double t_stop) {
  if (!s || n < 2 || n > SETAE_OUTPUT_N_MAX) return SETAE_ERR_INVALID;
  if (!isnan(t_stop) && !setae_in_scale(t_stop)) return SETAE_ERR_INVALID;
  s->n_out = n;
  s->t_stop = t_stop;
  return SETAE_OK;
}

int setae_scene_set_rtol(setae_scene *s, double rtol) {
  if (!s || !(rtol >= 1e-14 && rtol <= 1e-2)) return SETAE_ERR_INVALID;
  s->rtol = rtol;
  return SETAE_OK;
}

const setae_material *setae_scene_material(const setae_scene *s) { return s->material; }
const setae_protocol *setae_scene_protocol(const setae_scene *s) { return s->protocol; }
setae_foundation_type setae_scene_foundation(const setae_scene *s) { return s->foundation; }
double setae_scene_k_inf(const setae_scene *s) { return s->k_inf; }
double setae_scene_R(const setae_scene *s) { return s->R; }
setae_adhesion_law setae_scene_adhesion(const setae_scene *s) { return s->adhesion; }
double setae_scene_dl_max(const setae_scene *s) { return s->dl_max; }
double setae_scene_p_c(const setae_scene *s) { return s->p_c; }

/* From the current foundation: P_c as given, Kendall's from G_c, or p_c A_e. */
double setae_scene_P_c(const setae_scene *s) {
  if (!s || s->foundation != SETAE_FOUNDATION_DISCRETE ||
      (s->adhesion != SETAE_ADHESION_PC && s->adhesion != SETAE_ADHESION_SCHAPERY))
    return NAN;
  if (!isnan(s->P_c)) return s->P_c;
  if (!isnan(s->G_k)) return kendall_P_c(&s->disc.array, s->G_k);
  return s->p_c * s->fib.A_e;
}
size_t setae_scene_output_n(const setae_scene *s) { return s->n_out; }
double setae_scene_t_stop(const setae_scene *s) { return s->t_stop; }
double setae_scene_rtol(const setae_scene *s) { return s->rtol; }

/* The first knot at which a protocol that has unloaded loads again (the end of the first piece
 * that rises after one that fell), or 0 if it loads and then unloads. The tail of a protocol
 * without end counts as a piece (see setae_protocol_is_load_unload). */
static size_t reloading_knot(const setae_protocol *p) {
  size_t n = setae_protocol_nknots(p);
  int down = 0;
  for (size_t k = 0; k < n; k++) {
    if (k + 1 >= n && isfinite(setae_protocol_t_final(p))) break;
    double r = setae_protocol_rate_on(p, k);
    if (r < 0) down = 1;
    if (down && r > 0) return k + 1 < n ? k + 1 : k;
  }
  return 0;
}

/* The restrictions of the homogenized model (Sections 2-5) on a complete scene: a sphere at the
 * origin, a pressure-form law, a protocol that loads and then unloads, no adhesive unloading of a
 * force table, a start at Q >= 0 and delta0(0+) >= 0. NULL when the scene passes. */
static const char *homogenized_fault(const setae_scene *s, int *st, setae_scene_fault *f,
                                     size_t *at) {
  if (setae_protocol_is_cyclic(s->protocol)) { /* issue 22 */
    *st = SETAE_ERR_UNSUPPORTED;
    *f = SETAE_SCENE_FAULT_PROTOCOL;
    return "type = cyclic needs [foundation] type = discrete (the homogenized model loads once "
           "and unloads once; it has no re-loading)";
  }
  if (s->punch.shape != SETAE_PUNCH_SPHERE || s->punch.x0 != 0 || s->punch.y0 != 0) {
    *st = SETAE_ERR_UNSUPPORTED;
    *f = SETAE_SCENE_FAULT_PUNCH_SHAPE;
    return "the homogenized model needs a sphere at the origin; use [foundation] type = discrete";
  }
  if (s->tilt_x != 0 || s->tilt_y != 0) {
    *st = SETAE_ERR_UNSUPPORTED;
    *f = SETAE_SCENE_FAULT_PUNCH_SHAPE;
    return "the homogenized model needs an aligned punch (tilt 0); use [foundation] type = "
           "discrete";
  }
  if (s->strength != SETAE_STRENGTH_UNIFORM) {
    *f = SETAE_SCENE_FAULT_STRENGTH;
    return "strength statistics (a strength law other than uniform) need [foundation] type = "
           "discrete: the homogenized model has one critical pressure";
  }
  if (!isnan(s->P_c) || !isnan(s->G_k)) {
    *f = SETAE_SCENE_FAULT_LAW_CONSTANT;
    return "a critical pillar force P_c (given, or Kendall's from G_c) needs the discrete "
           "foundation; the homogenized laws take the critical pressure p_c";
  }
  if (setae_protocol_control(s->protocol) == SETAE_CONTROL_FORCE &&
      !setae_protocol_is_step_hold_retract(s->protocol) && s->adhesion != SETAE_ADHESION_NONE &&
      setae_protocol_t_unload(s->protocol) < setae_protocol_t_final(s->protocol)) {
    *st = SETAE_ERR_UNSUPPORTED;
    *f = SETAE_SCENE_FAULT_LAW;
    return "a force table that unloads can only be combined with law = none (adhesive unloading "
           "under force control is not supported; use type = step-hold-retract, which retracts "
           "under displacement control)";
  }
  if (setae_protocol_control(s->protocol) == SETAE_CONTROL_FORCE &&
      setae_protocol_knot_values(s->protocol)[0] < 0) {
    *f = SETAE_SCENE_FAULT_KNOT;
    return "a force table must start at Q >= 0 (loading is non-adhesive)";
  }
  if (!setae_protocol_is_load_unload(s->protocol)) {
    *st = SETAE_ERR_UNSUPPORTED;
    *f = SETAE_SCENE_FAULT_KNOT;
    *at = reloading_knot(s->protocol);
    return "the protocol must load (non-decreasing delta0) and then unload (non-increasing); "
           "re-loading after unloading is not supported";
  }
  if (setae_protocol_knot_values(s->protocol)[0] < 0) {
    *f = SETAE_SCENE_FAULT_KNOT;
    return "delta0(0+) must be >= 0 (the punch starts in contact or above the surface)";
  }
  return NULL;
}

/* The restrictions of the discrete engine (setae/discrete.h), which runs any punch and any
 * protocol (loading, unloading and reloading, force-controlled unloading with any law): a force
 * table starts at Q >= 0 and delta0(0+) >= 0 (no pillar is attached at t = 0); the law's critical
 * force P_c in the scale range; no homogenized Gc, b, chi form. NULL when the scene passes. */
static const char *discrete_fault(const setae_scene *s, setae_scene_fault *f) {
  if (s->adhesion == SETAE_ADHESION_SCHAPERY && !isnan(s->chi)) {
    *f = SETAE_SCENE_FAULT_LAW_CONSTANT;
    return "the Gc, b, chi form of Schapery's law is the homogenized one; on a discrete array "
           "give P_c, p_c or Kendall's G_c (setae_scene_set_adhesion_schapery_kendall)";
  }
  if ((s->adhesion == SETAE_ADHESION_PC || s->adhesion == SETAE_ADHESION_SCHAPERY) &&
      !setae_in_scale(setae_scene_P_c(s))) {
    *f = SETAE_SCENE_FAULT_LAW_CONSTANT;
    return "the critical pillar force P_c (p_c A_e, or Kendall's sqrt(8 pi E_inf G_c b^3)) must "
           "lie in [1e-60, 1e60]";
  }
  if (s->strength != SETAE_STRENGTH_UNIFORM && s->adhesion == SETAE_ADHESION_NONE) {
    *f = SETAE_SCENE_FAULT_STRENGTH;
    return "a strength law other than uniform needs an adhesion law with a strength (slp, pc or "
           "schapery): law = none has none to scatter";
  }
  if (setae_protocol_control(s->protocol) == SETAE_CONTROL_FORCE &&
      setae_protocol_knot_values(s->protocol)[0] < 0) {
    *f = SETAE_SCENE_FAULT_KNOT;
    return "a force table must start at Q >= 0 (no pillar is attached at t = 0)";
  }
  if (setae_protocol_knot_values(s->protocol)[0] < 0 &&
      !setae_protocol_is_cyclic(s->protocol)) { /* a cycle may start at delta_min < 0 */
    *f = SETAE_SCENE_FAULT_KNOT;
    return "delta0(0+) must be >= 0 (the punch starts in contact or above the surface)";
  }
  return NULL;
}

int setae_scene_check_fault(const setae_scene *s, setae_scene_fault *fault, size_t *knot,
                            char *msg, size_t msglen) {
  const char *why = NULL;
  int st = SETAE_ERR_INVALID;
  setae_scene_fault f = SETAE_SCENE_FAULT_NONE;
  size_t at = 0;
  if (!s) {
    why = "no scene";
  } else if (!s->material) {
    why = "no material set";
    f = SETAE_SCENE_FAULT_MATERIAL;
  } else if (isnan(s->k_inf)) {
    why = "no foundation set";
    f = SETAE_SCENE_FAULT_FOUNDATION;
  } else if (!s->has_punch) {
    why = "no punch set";
    f = SETAE_SCENE_FAULT_PUNCH;
  } else if (!s->protocol) {
    why = "no protocol set";
    f = SETAE_SCENE_FAULT_PROTOCOL;
  } else if (s->foundation == SETAE_FOUNDATION_DISCRETE) {
    why = discrete_fault(s, &f); /* every fault here is SETAE_ERR_INVALID */
  } else {
    why = homogenized_fault(s, &st, &f, &at);
  }
  if (!why && s && !isfinite(setae_protocol_t_final(s->protocol)) && isnan(s->t_stop) &&
      !setae_protocol_is_step_hold_retract(s->protocol) &&
      !setae_protocol_cyclic_to_detachment(s->protocol)) {
    why = "the protocol has no end and no t_stop is given";
    f = SETAE_SCENE_FAULT_T_STOP;
  }
  if (fault) *fault = f;
  if (knot) *knot = at;
  if (why) {
    if (msg && msglen) snprintf(msg, msglen, "%s", why);
    return st;
  }
  if (msg && msglen) msg[0] = '\0';
  return SETAE_OK;
}

int setae_scene_check(const setae_scene *s, char *msg, size_t msglen) {
  return setae_scene_check_fault(s, NULL, NULL, msg, msglen);
}

/* 1 if u is 1 to 15 printable ASCII characters other than ',' '[' ']' '"' */
static int unit_name_ok(const char *u) {
  size_t n = 0;
  for (; u[n]; n++)
    if (u[n] < 0x21 || u[n] > 0x7e || u[n] == ',' || u[n] == '[' || u[n] == ']' || u[n] == '"')
      return 0;
  return n >= 1 && n <= 15;
}

int setae_scene_set_units(setae_scene *s, const char *length, const char *force,
                          const char *time) {
  if (!s) return SETAE_ERR_INVALID;
  if (!length && !force && !time) {
    s->unit_length[0] = s->unit_force[0] = s->unit_time[0] = '\0';
    return SETAE_OK;
  }
  if (!length || !force || !time || !unit_name_ok(length) || !unit_name_ok(force) ||
      !unit_name_ok(time))
    return SETAE_ERR_INVALID;
  snprintf(s->unit_length, sizeof s->unit_length, "%s", length);
  snprintf(s->unit_force, sizeof s->unit_force, "%s", force);
  snprintf(s->unit_time, sizeof s->unit_time, "%s", time);
  return SETAE_OK;
}

int setae_scene_units(const setae_scene *s, const char **length, const char **force,
                      const char **time) {
  int named = s && s->unit_length[0];
  if (length) *length = named ? s->unit_length : NULL;
  if (force) *force = named ? s->unit_force : NULL;
  if (time) *time = named ? s->unit_time : NULL;
  return named;
}
