/* main.c: a program that uses an installed libsetae, as README.md shows (tests/cli_install.sh
 * builds it with find_package and with pkg-config). Runs a shipped scene on the homogenized
 * solver and checks it against values that share no code with the solver: the pull-off force of
 * the closed form (setae/exact.h) and the detachment time t_end = t_m + (dl_max + delta00)/V
 * (eq. 6). Usage: consumer models/winkler_slp.ini (delta00 = 0.1, t_m = 10, V = 0.02). */
#include <stdio.h>

#include <setae/error.h>
#include <setae/exact.h>
#include <setae/io.h>
#include <setae/version.h>

static int close_to(double got, double want, double tol) {
  double d = got > want ? got - want : want - got, w = want > 0 ? want : -want;
  return d <= tol * w;
}

int main(int argc, char **argv) {
  char err[1024];
  setae_scene *sc = NULL;
  setae_solver *s = NULL;
  if (argc != 2 || setae_scene_load(argv[1], &sc, err, sizeof err) != SETAE_OK) {
    fprintf(stderr, "%s\n", argc != 2 ? "usage: consumer SCENE" : err);
    return 2;
  }
  int bad = setae_solver_create(sc, &s) != SETAE_OK || setae_solver_run(s) != SETAE_OK;
  const setae_summary *S = bad ? NULL : setae_solver_summary(s);
  const setae_material *m = setae_scene_material(sc);
  setae_exact_winkler_slp p = {setae_material_nterms(m), setae_material_g(m),
                               setae_material_tau(m), setae_scene_k_inf(sc), setae_scene_R(sc),
                               0.1, 10, 0.02, setae_scene_dl_max(sc)};
  setae_exact_winkler_slp_events ev;
  bad = bad || setae_exact_winkler_slp_solve(&p, &ev) != SETAE_OK;
  double t_end = p.t_m + (p.dl_max + p.delta00) / p.V;
  if (!bad)
    printf("libsetae %s (headers %s): Q_pulloff = %.10g (closed form %.10g), "
           "t_end = %.10g (%.10g)\n", setae_version(), SETAE_VERSION_STRING, S->Q_pulloff,
           ev.Q_pulloff, S->t_end, t_end);
  bad = bad || setae_version_number() != SETAE_VERSION_NUMBER ||
        !close_to(S->Q_pulloff, ev.Q_pulloff, 1e-6) || !close_to(S->t_end, t_end, 1e-9);
  setae_solver_free(&s);
  setae_scene_free(&sc);
  return bad;
}
