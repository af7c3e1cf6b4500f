/* scene_material.c: the [material] section of a scene or material file. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "io/scene_reader.h"
#include "setae/error.h"

/* [material]: model = standard-solid (rho, tau) | prony (g, tau lists of equal length). */
static int read_spectrum(load_state *st, scene_values *v) {
  static const char *const models[] = {"standard-solid", "prony"};
  if (!sr_require(st, K_MODEL, "")) return 0;
  int m = sr_choice(st, K_MODEL, models, 2, "'standard-solid' or 'prony'");
  if (m < 0) return 0;
  v->prony = m == 1;
  if (!v->prony) {
    return sr_forbid(st, K_G, K_MODEL) && sr_require(st, K_RHO, " for model = standard-solid") &&
           sr_require(st, K_TAU, " for model = standard-solid") &&
           sr_scalar_number(st, K_RHO, RANGE_RHO, &v->rho) &&
           sr_scalar_number(st, K_TAU, RANGE_SCALE, &v->tau);
  }
  if (!sr_forbid(st, K_RHO, K_MODEL) || !sr_require(st, K_G, " for model = prony") ||
      !sr_require(st, K_TAU, " for model = prony") ||
      !sr_number_list(st, K_G, RANGE_WEIGHT, &v->g) ||
      !sr_number_list(st, K_TAU, RANGE_SCALE, &v->taus))
    return 0;
  if (v->g.n != v->taus.n) {
    sr_fail(st, SETAE_ERR_INVALID, st->raw[K_TAU].line,
            "[material] tau: expected %zu values (as many as g), got %zu", v->g.n, v->taus.n);
    return 0;
  }
  double gsum = 0;
  for (size_t i = 0; i < v->g.n; i++) gsum += v->g.v[i];
  if (!(gsum <= SETAE_SCALE_MAX)) {
    sr_fail(st, SETAE_ERR_INVALID, st->raw[K_G].line,
            "[material] g: expected weights with sum g <= " SR_MAX
            " (so that rho = 1/(1 + sum g) >= " SR_MIN "), got sum g = %g",
            gsum);
    return 0;
  }
  return 1;
}

/* issue 21: the optional E_inf or E_0 (the relaxed or the glassy modulus, E_0 = E_inf/rho) into
 * v->mat_E_inf, in the file's own units; both given must agree to 1e-6 relative. */
static int read_modulus(load_state *st, scene_values *v) {
  int hi = st->raw[K_MAT_E_INF].line != 0, h0 = st->raw[K_MAT_E_0].line != 0;
  if (!hi && !h0) return 1;
  double rho = v->rho;
  if (v->prony) {
    double gsum = 0;
    for (size_t i = 0; i < v->g.n; i++) gsum += v->g.v[i];
    rho = 1 / (1 + gsum);
  }
  double Ei = 0, E0 = 0;
  if ((hi && !sr_scalar_number(st, K_MAT_E_INF, RANGE_SCALE, &Ei)) ||
      (h0 && !sr_scalar_number(st, K_MAT_E_0, RANGE_SCALE, &E0)))
    return 0;
  if (hi && h0 && !(fabs(E0 * rho - Ei) <= 1e-6 * Ei)) {
    sr_fail(st, SETAE_ERR_INVALID, st->raw[K_MAT_E_0].line,
            "[material] E_0: expected E_inf/rho = %.10g (E_inf on line %d, rho = %.10g), got '%s'",
            Ei / rho, st->raw[K_MAT_E_INF].line, rho, st->raw[K_MAT_E_0].seg[0].text);
    return 0;
  }
  int k = hi ? K_MAT_E_INF : K_MAT_E_0;
  v->mat_E_inf = hi ? Ei : E0 * rho;
  v->mat_E_line = st->raw[k].line;
  char path[400];
  sr_escape(path, sizeof path, st->path);
  snprintf(v->mat_E_where, sizeof v->mat_E_where, "%s at %s:%d", sr_key_desc[k].name, path,
           st->raw[k].line);
  if (!(v->mat_E_inf >= SETAE_SCALE_MIN)) {
    sr_fail(st, SETAE_ERR_INVALID, st->raw[k].line,
            "[material] E_0: expected E_0 rho = E_inf in [" SR_MIN ", " SR_MAX "], got %g",
            v->mat_E_inf);
    return 0;
  }
  return 1;
}

/* [material]: file = PATH (issue 21), or the spectrum and the optional modulus. */
int sr_read_material(load_state *st, scene_values *v) {
  if (!sr_section_present(st, SEC_MATERIAL)) return 0;
  if (st->raw[K_MAT_FILE].line) return sr_read_material_file(st, v);
  return read_spectrum(st, v) && read_modulus(st, v);
}

/* See scene_reader.h. The interconversion (SETAE_ERR_ROOT) is a property of the whole spectrum;
 * it is reported at the g key (rho for the standard solid), the tau key's line named too. */
int sr_material_ok(load_state *st, const scene_values *v, int rc) {
  if (rc == SETAE_OK) return 1;
  int k = v->prony ? K_G : K_RHO;
  if (rc == SETAE_ERR_ROOT) {
    sr_fail(st, rc, st->raw[k].line,
            "[material] %s: expected a spectrum whose creep function can be computed (with tau "
            "on line %d): the relaxation-to-creep interconversion failed (%s)",
            sr_key_desc[k].name, st->raw[K_TAU].line, setae_strerror(rc));
    return 0;
  }
  return sr_setter_ok(st, rc, k, "cannot create the material");
}
