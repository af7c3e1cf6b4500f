/* test_solver_hardening.c: the solver-side defects of the 2026-12 audit, one check per class:
 * an unaffordable dense DAE is refused (no crash), GSL never aborts, huge t_stop does not move
 * the events, an unresolvable retraction and an unresolvable Schapery p_c are refused with a
 * message, large scales do not overflow, results are finite or the run fails. */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "setae/error.h"
#include "setae/scene.h"
#include "setae/solver.h"

/* Winkler k_inf = 0.01, sphere R, step-hold-retract delta 0.1, t_hold 10, speed V; law slp
 * dl_max (or schapery p_c when pc > 0); standard solid rho 0.1, tau 1 */
static setae_scene *shr_scene(double R, double V, double dl_max, double pc, double t_stop) {
  setae_scene *sc = NULL;
  setae_material *m = NULL;
  setae_protocol *p = NULL;
  CHECK(setae_scene_create(&sc) == SETAE_OK);
  CHECK(setae_material_create_standard_solid(0.1, 1.0, &m) == SETAE_OK);
  CHECK(setae_protocol_create_step_hold_retract(SETAE_CONTROL_DISPLACEMENT, 0.1, 10, V, &p) ==
        SETAE_OK);
  CHECK(setae_scene_set_material(sc, m) == SETAE_OK);
  CHECK(setae_scene_set_winkler(sc, 0.01) == SETAE_OK);
  CHECK(setae_scene_set_sphere(sc, R) == SETAE_OK);
  CHECK(setae_scene_set_protocol(sc, p) == SETAE_OK);
  if (pc > 0)
    CHECK(setae_scene_set_adhesion_schapery(sc, pc) == SETAE_OK);
  else if (dl_max >= 0)
    CHECK(setae_scene_set_adhesion_slp(sc, dl_max) == SETAE_OK);
  else
    CHECK(setae_scene_set_adhesion_none(sc) == SETAE_OK);
  CHECK(setae_scene_set_output(sc, 101, t_stop) == SETAE_OK);
  setae_material_free(&m);
  setae_protocol_free(&p);
  return sc;
}

static int run(setae_scene *sc, setae_solver **out) {
  CHECK(setae_solver_create(sc, out) == SETAE_OK);
  int st = setae_solver_run(*out);
  if (st) printf("  run: %s: %s\n", setae_strerror(st), setae_solver_message(*out));
  return st;
}

static double bad_fn(double x, void *p) {
  (void)p;
  return x * x + 1; /* no root: GSL's bracket check fails */
}

/* item 1: 500 Prony terms, Schapery, a table that unloads in two pieces: the moment
 * formulation would need 252001 unknowns; refused with a message before any allocation */
static void dense_limit(size_t n) {
  double *g = malloc(n * sizeof *g), *tau = malloc(n * sizeof *tau);
  for (size_t i = 0; i < n; i++) {
    g[i] = 0.5 / (double)n;
    tau[i] = pow(10.0, -3.0 + 6.0 * (double)i / (double)(n - 1));
  }
  setae_scene *sc = NULL;
  setae_material *m = NULL;
  setae_protocol *p = NULL;
  const double t[] = {0, 1, 2, 3}, v[] = {0, 0.1, 0.05, -0.05};
  CHECK(setae_scene_create(&sc) == SETAE_OK);
  CHECK(setae_material_create_prony(n, g, tau, &m) == SETAE_OK);
  CHECK(setae_protocol_create_table(SETAE_CONTROL_DISPLACEMENT, 4, t, v, &p) == SETAE_OK);
  CHECK(setae_scene_set_material(sc, m) == SETAE_OK);
  CHECK(setae_scene_set_winkler(sc, 0.01) == SETAE_OK);
  CHECK(setae_scene_set_sphere(sc, 5) == SETAE_OK);
  CHECK(setae_scene_set_protocol(sc, p) == SETAE_OK);
  CHECK(setae_scene_set_adhesion_schapery(sc, 5e-4) == SETAE_OK);
  setae_solver *sv = NULL;
  int st = run(sc, &sv);
  CHECK(st == SETAE_ERR_UNSUPPORTED);
  CHECK(strstr(setae_solver_message(sv), "dense solver's limit") != NULL);
  CHECK(setae_solver_summary(sv) == NULL);
  setae_solver_free(&sv);
  setae_material_free(&m);
  setae_protocol_free(&p);
  setae_scene_free(&sc);
  free(g);
  free(tau);
}

int main(void) {
  /* item 1 */
  dense_limit(500);
  dense_limit(60);

  /* item 2: after the library is used, a GSL error returns a status instead of aborting */
  {
    setae_scene *sc = shr_scene(5, 0.02, 0.0666666667, 0, NAN);
    setae_solver *sv = NULL;
    CHECK(setae_solver_create(sc, &sv) == SETAE_OK);
    gsl_function F = {bad_fn, NULL};
    gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    CHECK(gsl_root_fsolver_set(s, &F, 0, 1) == GSL_EINVAL); /* would abort with the default */
    gsl_root_fsolver_free(s);
    setae_solver_free(&sv);
    setae_scene_free(&sc);
  }

  /* item 4: a huge t_stop does not move the events: t_inc = t_m + dl_max/V, t_end = t_m +
   * (dl_max + delta00)/V exactly (eqs. 5-6 with a(t) independent of the material) */
  const double dl = 0.0666666667, V = 0.02;
  const double stops[] = {1e6, 1e12, 1e18, 1e40};
  for (int k = 0; k < 4; k++) {
    setae_scene *sc = shr_scene(5, V, dl, 0, stops[k]);
    setae_solver *sv = NULL;
    CHECK(run(sc, &sv) == SETAE_OK);
    const setae_summary *S = setae_solver_summary(sv);
    CHECK(S != NULL);
    if (S) {
      printf("t_stop %g: t_inc %.12g t_end %.12g\n", stops[k], S->t_inc, S->t_end);
      CHECK_CLOSE(S->t_inc, 10 + dl / V, 1e-9);
      CHECK_CLOSE(S->t_end, 10 + (dl + 0.1) / V, 1e-9);
    }
    setae_solver_free(&sv);
    setae_scene_free(&sc);
  }

  /* item 5: a retraction the absolute clock cannot resolve is refused, not run to nan */
  {
    const double Vs[] = {1e20, 1e50};
    for (int k = 0; k < 2; k++) {
      setae_scene *sc = shr_scene(5, Vs[k], dl, 0, NAN);
      setae_solver *sv = NULL;
      CHECK(run(sc, &sv) == SETAE_ERR_UNSUPPORTED);
      CHECK(strstr(setae_solver_message(sv), "cannot resolve") != NULL);
      CHECK(setae_solver_summary(sv) == NULL);
      setae_solver_free(&sv);
      setae_scene_free(&sc);
    }
    /* a fast one that it can: t_m and Q_m are finite, t_end = t_m + (dl + delta00)/V */
    setae_scene *sc = shr_scene(5, 1e8, dl, 0, NAN);
    setae_solver *sv = NULL;
    CHECK(run(sc, &sv) == SETAE_OK);
    const setae_summary *S = setae_solver_summary(sv);
    CHECK(S && isfinite(S->t_m) && isfinite(S->Q_m));
    if (S) CHECK_CLOSE(S->dt_end, (dl + 0.1) / 1e8, 1e-9);
    setae_solver_free(&sv);
    setae_scene_free(&sc);
  }

  /* item 6: p_c below the rounding noise of Schapery's functional is refused; at the threshold
   * the run works and approaches law none (t_end within 1e-4) */
  {
    setae_scene *sc = shr_scene(5, V, 0, 1e-20, NAN);
    setae_solver *sv = NULL;
    CHECK(run(sc, &sv) == SETAE_ERR_UNSUPPORTED);
    CHECK(strstr(setae_solver_message(sv), "law = none") != NULL);
    setae_solver_free(&sv);
    setae_scene_free(&sc);
    setae_scene *s1 = shr_scene(5, V, 0, 2e-9, NAN), *s0 = shr_scene(5, V, -1, 0, NAN);
    setae_solver *v1 = NULL, *v0 = NULL;
    CHECK(run(s1, &v1) == SETAE_OK && run(s0, &v0) == SETAE_OK);
    const setae_summary *S1 = setae_solver_summary(v1), *S0 = setae_solver_summary(v0);
    if (S1 && S0) {
      printf("p_c 2e-9: t_end %.10g (law none %.10g)\n", S1->t_end, S0->t_end);
      CHECK_CLOSE(S1->t_end, S0->t_end, 1e-4);
      /* issue 18: the pull-off is the tension just before detachment (it had been the kink at
       * t_inc, +Q_m): for a small p_c the edge holds p = -p_c sqrt(Psi(0)) and the contact's
       * pressure is linear in r^2 with slope k_inf Psi(t)/(2R), so Q = pi s (-p_e + k_inf Psi s
       * /(4R)) is least at -pi R p_e^2/(k_inf Psi(t)), to O(p_c) (1.7e-6 here) */
      const double Psi = 1 + 9 * exp(-S1->t_pulloff), pe2 = 2e-9 * 2e-9 * 10;
      printf("p_c 2e-9: Q_pulloff %.10g (small-p_c limit %.10g)\n", S1->Q_pulloff,
             -M_PI * 5 * pe2 / (0.01 * Psi));
      CHECK(S1->Q_pulloff < 0 && !S1->pulloff_at_kink);
      CHECK_CLOSE(S1->Q_pulloff, -M_PI * 5 * pe2 / (0.01 * Psi), 1e-5);
      CHECK(S1->t_pulloff < S1->t_end && S1->t_pulloff > S1->t_end - 1e-4);
    }
    setae_solver_free(&v1);
    setae_solver_free(&v0);
    setae_scene_free(&s1);
    setae_scene_free(&s0);
  }

  /* item 7: a large punch: Q scales exactly as R (Q = pi k_inf (s delta0 - s^2/4R + sum M),
   * s = 2 R delta0 on loading), no overflow */
  {
    setae_scene *sa = shr_scene(5, V, dl, 0, NAN), *sb = shr_scene(5e50, V, dl, 0, NAN);
    setae_solver *va = NULL, *vb = NULL;
    CHECK(run(sa, &va) == SETAE_OK && run(sb, &vb) == SETAE_OK);
    const setae_summary *A = setae_solver_summary(va), *B = setae_solver_summary(vb);
    if (A && B) {
      CHECK_CLOSE(B->Q_m / A->Q_m, 1e50, 1e-12);
      CHECK_CLOSE(B->Q_pulloff / A->Q_pulloff, 1e50, 1e-7);
      CHECK(isfinite(B->Q_pulloff) && isfinite(B->Q_inc));
    }
    setae_solver_free(&va);
    setae_solver_free(&vb);
    setae_scene_free(&sa);
    setae_scene_free(&sb);
  }
  CHECK_DONE();
}
