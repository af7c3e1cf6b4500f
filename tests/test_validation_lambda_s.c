/* lambda_s = punch | uniform (issue 20): the two constants of the pillar's own backing term.
 * lambda_s enters c0 = 1/lambda_f + 1/lambda_s with delta = c0 P / E* (setae/lattice.h), so
 * lambda_s = P / (E* w) for the displacement w of the pillar's root disc (radius b) on the
 * half-space, computed here by quadrature of Boussinesq's point load w = P/(pi E* d), with no use
 * of the library's constants:
 *   punch   : Sneddon's rigid disc, pressure p(r) = P / (2 pi b sqrt(b^2 - r^2)); its (uniform)
 *             displacement at the centre, (1/(pi E*)) int p(r)/r dA = P/(2 E* b): lambda_s = 2b;
 *   uniform : p = P/(pi b^2); w(r) = (4 p b/(pi E*)) E(r/b) (E the complete elliptic integral of
 *             the second kind), mean over the disc (2/b^2) int_0^b w r dr = 16 p b/(3 pi E*)
 *             = 16 P/(3 pi^2 E* b): lambda_s = 3 pi^2 b/16.
 * w(r) of the uniform disc is itself checked at r = 0 (2 p b/E*) and against a direct 2-D
 * Boussinesq quadrature at r = b/2. Then the scene file: the names give those values. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <gsl/gsl_integration.h>
#include <gsl/gsl_sf_ellint.h>

#include "check.h"
#include "io/scene_load.h"
#include "setae/error.h"
#include "setae/scene.h"
#include "testkit.h"

static double punch_integrand(double r, void *ctx) { /* p(r)/r * 2 pi r, P = b = 1 */
  (void)ctx;
  return 2 * PI / (2 * PI * sqrt(1 - r * r));
}
static double w_uniform(double r) { /* p = b = E* = 1 */
  return 4 / PI * gsl_sf_ellint_Ecomp(r, GSL_PREC_DOUBLE);
}
static double mean_integrand(double r, void *ctx) {
  (void)ctx;
  return 2 * w_uniform(r) * r;
}
/* direct: w at (x0, 0) of p = 1 on the unit disc = (1/pi) int int 1/|x - x0| dA, in polar
 * coordinates about the load point: (1/pi) int_0^{2pi} rho_max(phi) dphi */
static double X0;
static double polar_integrand(double phi, void *ctx) {
  (void)ctx;
  double c = cos(phi);
  return (-X0 * c + sqrt(1 - X0 * X0 * (1 - c * c))) / PI;
}

static double quad(double (*f)(double, void *), double a, double b) {
  gsl_integration_workspace *w = gsl_integration_workspace_alloc(1000);
  gsl_function F = {f, NULL};
  double r = NAN, e = NAN;
  int st = gsl_integration_qags(&F, a, b, 0, 1e-13, 1000, w, &r, &e);
  CHECK(st == 0);
  gsl_integration_workspace_free(w);
  return r;
}

static double lambda_s_of(const char *val) {
  char text[1024], err[400] = "";
  snprintf(text, sizeof text,
           "[material]\nmodel = standard-solid\nrho = 0.5\ntau = 1\n"
           "[foundation]\ntype = discrete\nE_inf = 1\nnu = 0.5\nb = 1.5\nl = 4\nspacing = 4\n"
           "lattice = square\nbacking = none\nlambda_s = %s\n"
           "[punch]\nshape = flat\nradius_p = 10\n"
           "[protocol]\ntype = step-hold-retract\ncontrol = displacement\ndelta_max = 0.5\n"
           "t_hold = 1\nV = 0.5\n[adhesion]\nlaw = pc\nP_c = 0.3\n[output]\nn = 21\n",
           val);
  setae_scene *s = NULL;
  int rc = setae_scene_load_mem("l.ini", text, strlen(text), &s, err, sizeof err);
  double v = NAN;
  setae_discrete_array da;
  if (rc == SETAE_OK && setae_scene_discrete(s, &da) == SETAE_OK) v = da.array.lambda_s;
  if (rc != SETAE_OK) {
    const char *want = "l.ini:14: [foundation] lambda_s: expected a length > 0, 'punch' (2b) or "
                       "'uniform' (3 pi^2 b/16), got ";
    if (strncmp(err, want, strlen(want)) != 0) fprintf(stderr, "got '%s'\n", err);
    CHECK(strncmp(err, want, strlen(want)) == 0 && !s);
  }
  setae_scene_free(&s);
  return v;
}

int main(void) {
  /* punch: w = (1/(pi E*)) int p/r dA with P = b = 1 */
  double w_punch = quad(punch_integrand, 0, 1) / PI;
  printf("punch: w E* b / P = %.15g (1/2), lambda_s/b = %.15g\n", w_punch, 1 / w_punch);
  CHECK_CLOSE(w_punch, 0.5, 1e-12);
  /* uniform */
  CHECK_CLOSE(w_uniform(0), 2.0, 1e-14);
  X0 = 0.5;
  CHECK_CLOSE(w_uniform(0.5), quad(polar_integrand, 0, 2 * PI), 1e-11);
  double mean = quad(mean_integrand, 0, 1); /* p = b = E* = 1 */
  double lam = PI / mean;                   /* P = pi p b^2 = pi: lambda_s = P/(E* mean w) */
  printf("uniform: mean w E*/(p b) = %.15g (16/(3 pi) = %.15g), lambda_s/b = %.15g\n", mean,
         16 / (3 * PI), lam);
  CHECK_CLOSE(mean, 16 / (3 * PI), 1e-12);
  CHECK_CLOSE(lam, 3 * PI * PI / 16, 1e-12);
  CHECK_CLOSE(SETAE_LAMBDA_S_UNIFORM, lam, 1e-12);
  CHECK(SETAE_LAMBDA_S_PUNCH == 2.0);
  /* the scene file, b = 1.5 */
  CHECK_CLOSE(lambda_s_of("punch"), 2 * 1.5, 1e-15);
  CHECK_CLOSE(lambda_s_of("uniform"), lam * 1.5, 1e-12);
  CHECK_CLOSE(lambda_s_of("2.5"), 2.5, 1e-15);
  CHECK(isnan(lambda_s_of("Punch")));
  CHECK(isnan(lambda_s_of("uniform2")));
  CHECK_DONE();
}
