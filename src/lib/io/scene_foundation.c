/* scene_foundation.c: the [foundation] section: Winkler, fibrillar (geometry or c0bar) or the
 * discrete pillar array (geometry, backing layer and patch radius). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "io/scene_reader.h"
#include "setae/error.h"

/* The pillar geometry of a fibrillar or discrete foundation (E_inf, nu, b, l, spacing > 2b,
 * lattice, optional lambda_s) into v->fib; `when` names the variant that needs it. */
static int read_geometry(load_state *st, scene_values *v, const char *when) {
  static const char *const lattices[] = {"square", "hexagonal"};
  if (!sr_require(st, K_E_INF, when) || !sr_require(st, K_NU, when) ||
      !sr_require(st, K_B, when) || !sr_require(st, K_L, when) ||
      !sr_require(st, K_SPACING, when) || !sr_require(st, K_LATTICE, when) ||
      !sr_scalar_number(st, K_E_INF, RANGE_SCALE, &v->fib.E_inf) ||
      !sr_scalar_number(st, K_NU, RANGE_POISSON, &v->fib.nu) ||
      !sr_scalar_number(st, K_B, RANGE_SCALE, &v->fib.b) ||
      !sr_scalar_number(st, K_L, RANGE_SCALE, &v->fib.l) ||
      !sr_scalar_number(st, K_SPACING, RANGE_SCALE, &v->fib.spacing))
    return 0;
  if (!(v->fib.spacing > 2 * v->fib.b)) {
    sr_fail(st, SETAE_ERR_INVALID, st->raw[K_SPACING].line,
            "[foundation] spacing: expected a number > 2b = %.15g (pillars of radius b = %s must "
            "not overlap), got '%s'",
            2 * v->fib.b, st->raw[K_B].seg[0].text, st->raw[K_SPACING].seg[0].text);
    return 0;
  }
  int lat = sr_choice(st, K_LATTICE, lattices, 2, "'square' or 'hexagonal'");
  if (lat < 0) return 0;
  v->fib.lattice = lat == 0 ? SETAE_LATTICE_SQUARE : SETAE_LATTICE_HEXAGONAL;
  v->fib.lambda_s = NAN;
  if (!st->raw[K_LAMBDA_S].line) return 1;
  /* issue 20: the pillar's own backing term by name. lambda_s enters c0 = 1/lambda_f +
   * 1/lambda_s with delta = c0 P / E_inf*, so lambda_s = P / (E_inf* delta) of a disc of radius b
   * on the half-space: punch, Sneddon's rigid disc, P = 2 E* b delta (lambda_s = 2b); uniform,
   * the mean displacement of a uniform pressure P/(pi b^2) on the disc, 16 P/(3 pi^2 E* b)
   * (lambda_s = 3 pi^2 b/16, Bettscheider et al., JMPS 2021). validation/README.md derives both. */
  const char *text = sr_scalar_text(st, K_LAMBDA_S);
  if (!text) return 0;
  if (strcmp(text, "punch") == 0) {
    v->fib.lambda_s = SETAE_LAMBDA_S_PUNCH * v->fib.b;
    return 1;
  }
  if (strcmp(text, "uniform") == 0) {
    v->fib.lambda_s = SETAE_LAMBDA_S_UNIFORM * v->fib.b;
    return 1;
  }
  double x = 0;
  if (sr_parse_number(text, &x) != NUM_OK) {
    sr_fail(st, SETAE_ERR_PARSE, st->raw[K_LAMBDA_S].line,
            "[foundation] lambda_s: expected a length > 0, 'punch' (2b) or 'uniform' "
            "(3 pi^2 b/16), got '%s'",
            text);
    return 0;
  }
  return sr_scalar_number(st, K_LAMBDA_S, RANGE_SCALE, &v->fib.lambda_s);
}

/* nx or ny of patch = rectangle: an integer in [1, SETAE_LATTICE_N_MAX] (2e7). */
static int read_count(load_state *st, int k, long *out) {
  const char *text = sr_scalar_text(st, k);
  if (!text) return 0;
  double x = 0;
  num_status ns = sr_parse_number(text, &x);
  if (ns != NUM_OK || !(x >= 1 && x <= 2e7 && x == floor(x))) {
    sr_fail(st, ns == NUM_OK ? SETAE_ERR_INVALID : SETAE_ERR_PARSE, st->raw[k].line,
            "[foundation] %s: expected a pillar count, an integer >= 1 and <= 2e7, got '%s'",
            sr_key_desc[k].name, text);
    return 0;
  }
  *out = (long)x;
  return 1;
}

/* patch = disc (the default: the optional radius > 0, NaN: the engine's choice) | rectangle (nx,
 * ny pillar counts, nx ny <= 2e7; no radius). */
static int read_patch(load_state *st, scene_values *v) {
  static const char *const patches[] = {"disc", "rectangle"};
  static const int rect_keys[] = {K_NX, K_NY};
  static const int not_sites[] = {K_PATCH, K_RADIUS, K_NX, K_NY};
  v->rect_nx = v->rect_ny = 0;
  if (st->raw[K_SITES].line) /* issue 20: explicit sites are the whole sample */
    return sr_forbid_any(st, not_sites, 4, K_SITES) && sr_read_sites(st, v);
  int pk = 0;
  if (st->raw[K_PATCH].line) {
    pk = sr_choice(st, K_PATCH, patches, 2, "'disc' or 'rectangle'");
    if (pk < 0) return 0;
  }
  if (pk == 0) {
    int k = sr_first_present(st, rect_keys, 2);
    if (k >= 0) {
      if (st->raw[K_PATCH].line) return sr_forbid(st, k, K_PATCH);
      sr_fail(st, SETAE_ERR_PARSE, st->raw[k].line,
              "[foundation] %s: key used only with patch = rectangle (the patch is a disc)",
              sr_key_desc[k].name);
      return 0;
    }
    return !st->raw[K_RADIUS].line ||
           sr_scalar_number(st, K_RADIUS, RANGE_SCALE, &v->disc.radius);
  }
  if (!sr_forbid(st, K_RADIUS, K_PATCH) || !sr_require(st, K_NX, " for patch = rectangle") ||
      !sr_require(st, K_NY, " for patch = rectangle") || !read_count(st, K_NX, &v->rect_nx) ||
      !read_count(st, K_NY, &v->rect_ny))
    return 0;
  if ((double)v->rect_nx * (double)v->rect_ny > 2e7) {
    sr_fail(st, SETAE_ERR_INVALID, st->raw[K_NY].line,
            "[foundation] ny: expected nx ny <= 2e7 pillars (the largest patch), got %ld x %ld = "
            "%.3g",
            v->rect_nx, v->rect_ny, (double)v->rect_nx * (double)v->rect_ny);
    return 0;
  }
  return 1;
}

/* type = discrete: the geometry, backing = none | halfspace | layer (H > 0, layer only) and the
 * optional patch radius > 0 (NaN: the engine's choice). k_inf and c0bar are not used. */
static int read_discrete(load_state *st, scene_values *v) {
  static const char *const backings[] = {"none", "halfspace", "layer"};
  static const setae_backing backing_ids[] = {SETAE_BACKING_NONE, SETAE_BACKING_HALFSPACE,
                                              SETAE_BACKING_LAYER};
  static const int not_discrete[] = {K_K_INF, K_C0BAR};
  v->fibrillar = v->discrete = 1;
  if (!sr_forbid_any(st, not_discrete, 2, K_FTYPE) ||
      !read_geometry(st, v, " for type = discrete") ||
      !sr_require(st, K_BACKING, " for type = discrete"))
    return 0;
  int b = sr_choice(st, K_BACKING, backings, 3, "'none', 'halfspace' or 'layer'");
  if (b < 0) return 0;
  v->disc.array = v->fib;
  v->disc.backing.type = backing_ids[b];
  v->disc.backing.H = v->disc.backing.nu = NAN;
  v->disc.radius = NAN;
  if (v->disc.backing.type == SETAE_BACKING_LAYER) {
    if (!sr_require(st, K_H, " for backing = layer") ||
        !sr_scalar_number(st, K_H, RANGE_SCALE, &v->disc.backing.H))
      return 0;
    v->disc.backing.nu = v->fib.nu;
  } else if (!sr_forbid(st, K_H, K_BACKING)) {
    return 0;
  }
  return read_patch(st, v);
}

/* [foundation]: type = winkler (k_inf > 0) | fibrillar (E_inf > 0 and either the pillar
 * geometry nu in [0, 0.5], b > 0, l > 0, spacing > 2b, lattice = square | hexagonal and the
 * optional lambda_s > 0, or c0bar > 0 instead of the geometry) | discrete (the geometry, the
 * backing and the optional radius, read_discrete). */
int sr_read_foundation(load_state *st, scene_values *v) {
  static const char *const types[] = {"winkler", "fibrillar", "discrete"};
  static const int fib_keys[] = {K_E_INF,   K_NU,      K_B,        K_L,     K_SPACING,
                                 K_LATTICE, K_LAMBDA_S, K_C0BAR, K_BACKING, K_H, K_RADIUS,
                                 K_PATCH, K_NX, K_NY, K_SITES};
  static const int discrete_keys[] = {K_BACKING, K_H, K_RADIUS, K_PATCH, K_NX, K_NY, K_SITES};
  static const int geom_keys[] = {K_NU, K_B, K_L, K_SPACING, K_LATTICE, K_LAMBDA_S};
  const size_t n_geom = sizeof geom_keys / sizeof geom_keys[0];
  if (!sr_section_present(st, SEC_FOUNDATION) || !sr_require(st, K_FTYPE, "")) return 0;
  int t = sr_choice(st, K_FTYPE, types, 3, "'winkler', 'fibrillar' or 'discrete'");
  if (t < 0) return 0;
  if (t == 0)
    return sr_forbid_any(st, fib_keys, sizeof fib_keys / sizeof fib_keys[0], K_FTYPE) &&
           sr_require(st, K_K_INF, "") && sr_scalar_number(st, K_K_INF, RANGE_SCALE, &v->k_inf);
  if (t == 2) return read_discrete(st, v);

  v->fibrillar = 1;
  if (!sr_forbid(st, K_K_INF, K_FTYPE) ||
      !sr_forbid_any(st, discrete_keys, sizeof discrete_keys / sizeof discrete_keys[0], K_FTYPE))
    return 0;
  /* c0bar and the geometry exclude each other: whichever comes second is the one in error */
  int g = sr_first_present(st, geom_keys, n_geom);
  int c0line = st->raw[K_C0BAR].line;
  if (c0line && g >= 0) {
    if (st->raw[g].line < c0line)
      sr_fail(st, SETAE_ERR_PARSE, c0line,
              "[foundation] c0bar: key not used when the pillar geometry is given (%s on line %d)",
              sr_key_desc[g].name, st->raw[g].line);
    else
      sr_fail(st, SETAE_ERR_PARSE, st->raw[g].line,
              "[foundation] %s: key not used when c0bar is given (line %d)", sr_key_desc[g].name,
              c0line);
    return 0;
  }
  if (!sr_require(st, K_E_INF, " for type = fibrillar")) return 0;
  if (c0line) {
    v->from_c0bar = 1;
    return sr_scalar_number(st, K_E_INF, RANGE_SCALE, &v->fib.E_inf) &&
           sr_scalar_number(st, K_C0BAR, RANGE_SCALE, &v->c0bar);
  }
  return read_geometry(st, v, " for type = fibrillar (unless c0bar is given)");
}
