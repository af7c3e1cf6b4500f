/* fuzz_solver.c: libFuzzer target for the scene loader and the solver together. Every input is
 * a scene file; one that loads is solved with a small step cap and 33 output times. A run may
 * fail (status < 0, a one-line message, no results), but a run that succeeds must give only
 * finite numbers (NaN only where the summary documents "does not apply"), and nothing may
 * crash, hang or trip a sanitizer. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "discrete/engine_impl.h"
#include "io/scene_load.h"
#include "setae/discrete.h"
#include "setae/error.h"
#include "setae/io.h"
#include "setae/solver.h"

static void must(int ok, const char *what) {
  if (!ok) {
    fprintf(stderr, "fuzz_solver: %s\n", what);
    abort();
  }
}

/* all four values finite, or all four NaN (the event did not happen) */
static void group(const double *v, int n, const char *what) {
  int nf = 0, nn = 0;
  for (int k = 0; k < n; k++) {
    nf += isfinite(v[k]) != 0;
    nn += isnan(v[k]) != 0;
  }
  must(nf == n || nn == n, what);
}

/* A discrete scene: small patches only (the fuzzer must stay fast), a step cap; a run that
 * succeeds gives finite rows and pillar rows. */
static void run_discrete(const setae_scene *sc) {
  setae_discrete_array da;
  must(setae_scene_discrete(sc, &da) == SETAE_OK, "discrete getter");
  if (!isnan(da.radius) &&
      setae_lattice_count_estimate(da.array.lattice, da.array.spacing, da.radius) > 300)
    return;
  char msg[400];
  setae_discrete *d = NULL;
  int st = setae_discrete_create(sc, &d, msg, sizeof msg);
  if (st != SETAE_OK) {
    must(d == NULL && msg[0] && strchr(msg, '\n') == NULL, "create failure without a message");
    return;
  }
  if (isnan(da.radius) &&
      setae_lattice_count_estimate(da.array.lattice, da.array.spacing,
                                   dproblem_auto_radius(sc)) > 300) {
    setae_discrete_free(&d);
    return;
  }
  double t[17];
  const double tf = setae_protocol_t_final(setae_scene_protocol(sc));
  const double T = isfinite(tf) ? tf : 100.0;
  for (int k = 0; k < 17; k++) t[k] = T * k / 16.0;
  must(setae_discrete_set_output_times(d, 17, t) == SETAE_OK, "output times");
  must(setae_discrete_set_pillar_times(d, 2, t + 7) == SETAE_OK, "pillar times");
  must(setae_discrete_set_max_steps(d, 3000) == SETAE_OK, "max steps");
  st = setae_discrete_run(d);
  if (st != SETAE_OK) {
    const char *m = setae_discrete_message(d);
    must(st < 0 && m[0] && strchr(m, '\n') == NULL, "discrete failure without a one-line message");
    must(setae_discrete_get_summary(d) == NULL && setae_discrete_nrows(d) == 0,
         "failed discrete run has results");
  } else {
    const setae_discrete_row *r = setae_discrete_rows(d);
    for (size_t k = 0; k < setae_discrete_nrows(d); k++)
      must(isfinite(r[k].t) && isfinite(r[k].a) && isfinite(r[k].Q) &&
               (isfinite(r[k].delta) || (isnan(r[k].delta) && r[k].n_attached == 0)),
           "non-finite discrete row");
    const setae_pillar_row *p = setae_discrete_pillar_rows(d);
    for (size_t k = 0; k < setae_discrete_npillar_rows(d); k++)
      must(isfinite(p[k].P) && isfinite(p[k].delta) &&
               (p[k].state == SETAE_PILLAR_ATTACHED || p[k].P == 0),
           "bad pillar row");
    const setae_discrete_summary *S = setae_discrete_get_summary(d);
    must(S && isfinite(S->t_last) && S->n_contact_max > 0, "discrete summary");
  }
  setae_discrete_free(&d);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char err[512];
  setae_scene *sc = NULL;
  if (setae_scene_load_mem("fuzz.ini", data, size, &sc, err, sizeof err) != SETAE_OK) {
    must(sc == NULL, "a failed load returned a scene");
    must(err[0] != '\0' && strchr(err, '\n') == NULL, "load error is not one line");
    return 0;
  }
  if (setae_scene_foundation(sc) == SETAE_FOUNDATION_DISCRETE) {
    run_discrete(sc);
    setae_scene_free(&sc);
    return 0;
  }
  setae_solver *sv = NULL;
  int st = setae_solver_create(sc, &sv);
  if (st == SETAE_OK) {
    double t[33];
    const double tf = setae_protocol_t_final(setae_scene_protocol(sc));
    const double T = isfinite(tf) ? tf : 100.0;
    for (int k = 0; k < 33; k++) t[k] = T * k / 32.0;
    must(setae_solver_set_output_times(sv, 33, t) == SETAE_OK, "output times");
    must(setae_solver_set_max_steps(sv, 5000) == SETAE_OK, "max steps");
    st = setae_solver_run(sv);
    if (st != SETAE_OK) {
      const char *msg = setae_solver_message(sv);
      must(st < 0 && msg[0] && strchr(msg, '\n') == NULL, "failure without a one-line message");
      must(setae_solver_summary(sv) == NULL && setae_solver_nrows(sv) == 0, "failed run has results");
    } else {
      const setae_summary *S = setae_solver_summary(sv);
      const setae_row *r = setae_solver_rows(sv);
      for (size_t k = 0; k < setae_solver_nrows(sv); k++)
        must(isfinite(r[k].t) && isfinite(r[k].a) && isfinite(r[k].Q) &&
                 (isfinite(r[k].delta) || (isnan(r[k].delta) && r[k].phase == SETAE_PHASE_DETACHED)),
             "non-finite row");
      const double gm[4] = {S->t_m, S->delta_m, S->a_m, S->Q_m};
      const double gi[4] = {S->t_inc, S->delta_inc, S->a_inc, S->Q_inc};
      const double gp[4] = {S->t_pulloff, S->Q_pulloff, S->delta_pulloff, S->a_pulloff};
      group(gm, 4, "t_m group");
      group(gi, 4, "t_inc group");
      group(gp, 4, "pull-off group");
      must(isfinite(S->t_last), "t_last");
      must(!S->detached || (isfinite(S->t_end) && isfinite(S->delta_end)), "t_end");
    }
  }
  setae_solver_free(&sv);
  setae_scene_free(&sc);
  return 0;
}
