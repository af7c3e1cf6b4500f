#define _POSIX_C_SOURCE 200809L
/* discrete_hertz.c: issue 10, check 3: the half-space limit. Short stiff pillars (l = 0.1 b, so
 * 1/lambda_f = 0.04/b against 1/lambda_s = 0.5/b) on the finest lattice (s = 2.5 b), half-space
 * backing, a non-adhesive sphere under a force step held for 10 retardation times: by the
 * correspondence principle under force control the state at t is the elastic one at the load
 * Phi(t) Q0, so in the Hertz limit a(t)^3 ~ Phi(t) and a(inf)/a(0+) = rho^(-1/3); on a rigid base
 * (backing none, a Winkler foundation) a^4 ~ Phi(t) and the ratio is rho^(-1/4) (eq. 33).
 * Two discrete measures of the contact radius: the area-equivalent a_eff = sqrt(n_attached A_e /
 * pi) (the largest attached distance jumps with the lattice rings, and a_eff with the count), and
 * the one from the punch displacement, which has no lattice noise: a^2 = R delta0 (Hertz) and
 * a^2 = 2 R delta0 (Winkler), so a(inf)/a(0+) = sqrt(delta0(inf)/delta0(0+)) in both limits. Standard solid rho = 0.1, tau = 1
 * (theta = tau/rho = 10), R = 1000 b. Writes two CSVs: argv[1] the histories (t, a ratio for
 * each backing and the continuum curves), argv[2] the final ratio against a0/s for a sequence of
 * loads (the lattice convergence). Progress on stderr. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "setae/discrete.h"
#include "setae/error.h"
#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/scene.h"

static const double RHO = 0.1, TAU = 1, S = 2.5, R = 1000, T_END = 100;

static setae_discrete *run(setae_backing bk, double Q0, double radius, size_t nt,
                           const double *t) {
  setae_scene *sc = NULL;
  setae_material *m = NULL;
  setae_protocol *p = NULL;
  double tt[2] = {0, T_END}, vv[2] = {Q0, Q0};
  int st = setae_scene_create(&sc);
  if (!st) st = setae_material_create_standard_solid(RHO, TAU, &m);
  if (!st) st = setae_protocol_create_table(SETAE_CONTROL_FORCE, 2, tt, vv, &p);
  if (!st) st = setae_scene_set_material(sc, m);
  setae_discrete_array da = {{1, 0.5, 1, 0.1, S, SETAE_LATTICE_SQUARE, NAN}, {bk, NAN, 0.5},
                             radius};
  if (!st) st = setae_scene_set_discrete(sc, &da);
  if (!st) st = setae_scene_set_sphere(sc, R);
  if (!st) st = setae_scene_set_protocol(sc, p);
  if (!st) st = setae_scene_set_adhesion_none(sc);
  if (!st) st = setae_scene_set_output(sc, 2, NAN);
  setae_discrete *d = NULL;
  char msg[400] = "";
  if (!st) st = setae_discrete_create(sc, &d, msg, sizeof msg);
  if (!st) st = setae_discrete_set_method(d, SETAE_DISCRETE_IDA);
  if (!st) st = setae_discrete_set_rtol(d, 1e-8);
  if (!st) st = setae_discrete_set_event_rows(d, 0);
  if (!st) st = setae_discrete_set_output_times(d, nt, t);
  if (!st) st = setae_discrete_run(d);
  if (st) fprintf(stderr, "discrete_hertz: %s\n", d ? setae_discrete_message(d) : msg);
  setae_material_free(&m);
  setae_protocol_free(&p);
  setae_scene_free(&sc);
  if (st) setae_discrete_free(&d);
  return d;
}

static double a_eff(size_t n) { return sqrt((double)n * S * S / 3.14159265358979323846); }
static double phi(double t) { return 1 - (1 - RHO) * exp(-t * RHO / TAU); }

int main(int argc, char **argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: setae_discrete_hertz HISTORY.csv CONVERGENCE.csv\n");
    return 2;
  }
  FILE *fh = fopen(argv[1], "w"), *fc = fopen(argv[2], "w");
  if (!fh || !fc) {
    fprintf(stderr, "discrete_hertz: cannot open the output files\n");
    return 2;
  }
  enum { NT = 51 };
  double t[NT];
  for (int k = 0; k < NT; k++) t[k] = T_END * k / (NT - 1);
  /* the history: Q0 for a(0+) ~ 12 spacings in the half-space case */
  const double Q0 = 45;
  setae_discrete *dh = run(SETAE_BACKING_HALFSPACE, Q0, 45, NT, t);
  setae_discrete *dn = run(SETAE_BACKING_NONE, Q0, 45, NT, t);
  if (!dh || !dn) return 1;
  const setae_discrete_row *rh = setae_discrete_rows(dh), *rn = setae_discrete_rows(dn);
  size_t nh = setae_discrete_nrows(dh), nn = setae_discrete_nrows(dn);
  fprintf(fh, "t,a_ratio_halfspace,a_ratio_none,hertz_rho_cbrt,winkler_rho_qrt,n_halfspace,n_none,"
              "a_delta_ratio_halfspace,a_delta_ratio_none\n");
  for (size_t k = 0; k < nh && k < nn; k++)
    fprintf(fh, "%.6g,%.8f,%.8f,%.8f,%.8f,%zu,%zu,%.8f,%.8f\n", rh[k].t,
            a_eff(rh[k].n_attached) / a_eff(rh[0].n_attached),
            a_eff(rn[k].n_attached) / a_eff(rn[0].n_attached), cbrt(phi(rh[k].t) / RHO),
            pow(phi(rn[k].t) / RHO, 0.25), rh[k].n_attached, rn[k].n_attached,
            sqrt(rh[k].delta / rh[0].delta), sqrt(rn[k].delta / rn[0].delta));
  fprintf(stderr, "history: halfspace %zu -> %zu pillars, none %zu -> %zu\n", rh[0].n_attached,
          rh[nh - 1].n_attached, rn[0].n_attached, rn[nn - 1].n_attached);
  setae_discrete_free(&dh);
  setae_discrete_free(&dn);
  /* the lattice convergence of the final ratio: growing loads, growing a0/s */
  fprintf(fc, "backing,Q0,a0_over_s,n0,n_end,ratio_count,ratio_delta,theory,rel_err_count,"
              "rel_err_delta,seconds\n");
  const double loads[] = {5, 15, 45, 100};
  double tl[2] = {0, T_END};
  for (int b = 0; b < 2; b++) {
    setae_backing bk = b ? SETAE_BACKING_NONE : SETAE_BACKING_HALFSPACE;
    double theory = b ? pow(RHO, -0.25) : cbrt(1 / RHO);
    for (size_t k = 0; k < sizeof loads / sizeof loads[0]; k++) {
      /* the patch: 1.3 x the final contact radius of a Winkler/Hertz estimate, + 2 s */
      double radius = 0;
      if (b) radius = 1.3 * pow(4 * loads[k] * R * 0.5424 * S * S / 3.1416, 0.25) + 2 * S; /* k = 1/(c0 s^2) */
      else radius = 1.3 * cbrt(3 * R * loads[k] / 4) + 2 * S;
      struct timespec t0, t1;
      clock_gettime(CLOCK_MONOTONIC, &t0);
      setae_discrete *d = run(bk, loads[k], radius, 2, tl);
      clock_gettime(CLOCK_MONOTONIC, &t1);
      if (!d) return 1;
      const setae_discrete_row *r = setae_discrete_rows(d);
      double ratio = a_eff(r[1].n_attached) / a_eff(r[0].n_attached);
      double rd = sqrt(r[1].delta / r[0].delta);
      double sec = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
      fprintf(fc, "%s,%g,%.4g,%zu,%zu,%.6f,%.6f,%.6f,%.3e,%.3e,%.2f\n", b ? "none" : "halfspace",
              loads[k], a_eff(r[0].n_attached) / S, r[0].n_attached, r[1].n_attached, ratio, rd,
              theory, fabs(ratio - theory) / theory, fabs(rd - theory) / theory, sec);
      fflush(fc);
      fprintf(stderr, "%s Q0 = %g: %zu -> %zu pillars, ratio %.4f / %.4f (theory %.4f), %.1f s\n",
              b ? "none" : "halfspace", loads[k], r[0].n_attached, r[1].n_attached, ratio, rd,
              theory, sec);
      setae_discrete_free(&d);
    }
  }
  fclose(fh);
  fclose(fc);
  return 0;
}
