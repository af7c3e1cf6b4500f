/* test_output_discrete.c: the discrete engine's writers and finiteness checks (setae/io.h): the
 * headers and columns, NaN delta only on a row with no pillar attached (written "nan"), any other
 * non-finite value refused before a byte is written, and the summary check's "does not apply"
 * rule. Driven with hand-made rows, so it does not depend on the engine's numerics. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "setae/discrete.h"
#include "setae/error.h"
#include "setae/io.h"
#include "setae/protocol.h"
#include "setae/scene.h"

#include "scratch.h"

/* one transaction with one target written by ADD; returns the status */
static int write_rows(const char *path, size_t n, const setae_discrete_row *r, char *err,
                      size_t errlen) {
  setae_output *o = NULL;
  int st = setae_output_begin(&o);
  if (!st) st = setae_output_add_discrete_rows(o, path, n, r, err, errlen);
  if (!st) st = setae_output_commit(o, err, errlen);
  setae_output_abort(&o);
  return st;
}

static int write_pillars(const char *path, size_t n, const setae_pillar_row *r, char *err,
                         size_t errlen) {
  setae_output *o = NULL;
  int st = setae_output_begin(&o);
  if (!st) st = setae_output_add_pillar_rows(o, path, n, r, err, errlen);
  if (!st) st = setae_output_commit(o, err, errlen);
  setae_output_abort(&o);
  return st;
}

/* a scene with the given control (only the protocol matters to the summary check) */
static setae_scene *scene_with(setae_control c) {
  setae_scene *sc = NULL;
  setae_protocol *p = NULL;
  if (setae_scene_create(&sc)) return NULL;
  if (setae_protocol_create_step_hold_retract(c, 0.1, 1, 0.01, &p) ||
      setae_scene_set_protocol(sc, p))
    setae_scene_free(&sc);
  setae_protocol_free(&p);
  return sc;
}

static setae_discrete_summary finished(void) {
  setae_discrete_summary S;
  memset(&S, 0, sizeof S);
  S.t_m = 1, S.delta_m = 0.1, S.Q_m = 2;
  S.t_inc = 3, S.delta_inc = 0.05, S.Q_inc = -1;
  S.t_pulloff = 4, S.Q_pulloff = -2, S.delta_pulloff = 0.01;
  S.t_end = 5, S.delta_end = -0.01, S.detached = 1;
  S.t_jump = S.Q_jump = NAN;
  S.t_last = 5, S.radius = 1, S.r_touch_max = 0.5;
  return S;
}

int main(void) {
  snprintf(dir, sizeof dir, "/tmp/setae_output_discrete_XXXXXX");
  if (!mkdtemp(dir)) return 1;
  char err[512];

  /* the time history: header, columns, NaN delta on a row with nothing attached as "nan" */
  setae_discrete_row rows[3] = {{0, 0.1, 0.5, 2, 7, 0}, {1, 0.05, 0.25, -1, 3, 1},
                                {2, NAN, 0, 0, 0, 1}};
  CHECK(write_rows(at("h.csv"), 3, rows, err, sizeof err) == SETAE_OK);
  /* issue 21: the phase from delta0 between a row and the next (falling: unloading), and
   * detached once nothing is attached after contact */
  CHECK(holds(at("h.csv"), "t,delta,a,Q,n_attached,phase\n0,0.1,0.5,2,7,unloading\n"
                           "1,0.05,0.25,-1,3,unloading\n2,nan,0,0,0,detached\n"));
  /* the phase rule alone, by hand: rising, constant, a jump at one time (both rows take the
   * change to the next later time), falling, no contact before any and after contact */
  {
    setae_discrete_row h[7] = {{0, 0, 0, 0, 0, 0},      {1, 0.1, 0.2, 1, 5, 1},
                               {2, 0.1, 0.2, 0.5, 5, 1}, {2, 0.1, 0.2, 0.4, 4, 1},
                               {3, 0.1, 0.2, 0.3, 4, 1}, {4, 0.05, 0.1, -0.1, 2, 1},
                               {5, 0, 0, 0, 0, 1}};
    static const char *const want[7] = {"loading", "hold", "hold", "hold",
                                        "unloading", "unloading", "detached"};
    for (size_t k = 0; k < 7; k++) {
      const char *ph = setae_discrete_rows_phase(h, 7, 0, k);
      CHECK(ph && !strcmp(ph, want[k]));
    }
    CHECK(setae_discrete_rows_phase(h, 7, 0, 7) == NULL);
    /* force control: the phase follows Q (delta creeps on a force hold) */
    setae_discrete_row fq[3] = {{0, 0.1, 0.2, 1, 5, 0}, {1, 0.12, 0.2, 1, 5, 1},
                                {2, 0.13, 0.2, 0.5, 5, 1}};
    CHECK(!strcmp(setae_discrete_rows_phase(fq, 3, 1, 0), "hold"));
    CHECK(!strcmp(setae_discrete_rows_phase(fq, 3, 1, 1), "unloading"));
    CHECK(!strcmp(setae_discrete_rows_phase(fq, 3, 0, 0), "loading"));
  }
  /* NaN delta where a pillar is attached, and any infinite value, are refused before writing */
  rows[2].n_attached = 1;
  err[0] = '\0';
  CHECK(write_rows(at("bad1.csv"), 3, rows, err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(strstr(err, "row 3: delta = nan is not finite") != NULL);
  rows[2] = (setae_discrete_row){2, 0, 0, INFINITY, 0, 1};
  CHECK(write_rows(at("bad2.csv"), 3, rows, err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(strstr(err, "row 3: Q = inf is not finite") != NULL);
  rows[2] = (setae_discrete_row){2, 0, NAN, 0, 0, 1};
  CHECK(write_rows(at("bad3.csv"), 3, rows, err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(strstr(err, "row 3: a = nan") != NULL);
  CHECK(entries() == 1); /* only h.csv: nothing of the refused ones */
  put(at("keep.csv"), "old\n"); /* an existing target survives a refused write */
  CHECK(write_rows(at("keep.csv"), 3, rows, err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(holds(at("keep.csv"), "old\n"));
  remove(at("keep.csv"));

  /* the pillar snapshots: header, the state names, and every value finite */
  setae_pillar_row pr[3] = {{0.5, -0.02, 0, 1.5e-6, 0.001, SETAE_PILLAR_ATTACHED, 0.1},
                            {0.5, 0, 0, 0, 0, SETAE_PILLAR_FREE, 2},
                            {0.5, 0.02, 0, 0, -2e-4, SETAE_PILLAR_DETACHED, NAN}};
  CHECK(write_pillars(at("p.csv"), 3, pr, err, sizeof err) == SETAE_OK);
  CHECK(holds(at("p.csv"), "t,x,y,P,delta,state,strength\n"
                           "0.5,-0.02,0,1.5e-06,0.001,attached,0.1\n" /* issue 21: shortest round trip */
                           "0.5,0,0,0,0,free,2\n0.5,0.02,0,0,-0.0002,detached,nan\n"));
  pr[1].delta = NAN;
  CHECK(write_pillars(at("bad4.csv"), 3, pr, err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(strstr(err, "pillar row 2: delta = nan is not finite") != NULL);
  pr[1].delta = 0;
  pr[0].P = -INFINITY;
  CHECK(write_pillars(at("bad5.csv"), 3, pr, err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(strstr(err, "pillar row 1: P = -inf") != NULL);
  CHECK(entries() == 2);

  /* the summary: NaN where an event did not happen, finite where it did */
  setae_scene *disp = scene_with(SETAE_CONTROL_DISPLACEMENT);
  setae_scene *force = scene_with(SETAE_CONTROL_FORCE);
  CHECK(disp && force);
  if (!disp || !force) CHECK_DONE();
  setae_discrete_summary S = finished();
  CHECK(setae_discrete_summary_check_finite(&S, disp, err, sizeof err) == SETAE_OK);
  S.t_inc = S.delta_inc = S.Q_inc = NAN; /* no detachment: does not apply */
  S.t_end = S.delta_end = NAN, S.detached = 0;
  CHECK(setae_discrete_summary_check_finite(&S, disp, err, sizeof err) == SETAE_OK);
  S = finished();
  S.Q_pulloff = -INFINITY;
  CHECK(setae_discrete_summary_check_finite(&S, disp, err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(strstr(err, "Q_pulloff = -inf is not finite") != NULL);
  S = finished();
  S.Q_inc = NAN; /* the event happened: its force applies */
  CHECK(setae_discrete_summary_check_finite(&S, disp, err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(strstr(err, "Q_inc = nan") != NULL);
  S = finished();
  S.delta_pulloff = NAN; /* delta0 may be undefined under force control only */
  CHECK(setae_discrete_summary_check_finite(&S, disp, err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(setae_discrete_summary_check_finite(&S, force, err, sizeof err) == SETAE_OK);
  S = finished();
  S.t_end = S.delta_end = NAN; /* detached, but no time of it */
  CHECK(setae_discrete_summary_check_finite(&S, disp, err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(strstr(err, "t_end = nan") != NULL);
  S = finished();
  S.force_jump = 1; /* a jump without its time */
  CHECK(setae_discrete_summary_check_finite(&S, force, err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(strstr(err, "t_jump = nan") != NULL);
  S.t_jump = 4.5;
  CHECK(setae_discrete_summary_check_finite(&S, force, err, sizeof err) == SETAE_OK);
  S = finished();
  S.t_last = NAN;
  CHECK(setae_discrete_summary_check_finite(&S, disp, err, sizeof err) == SETAE_ERR_INVALID);
  S = finished();
  S.radius = INFINITY;
  CHECK(setae_discrete_summary_check_finite(&S, disp, err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(strstr(err, "radius = inf") != NULL);
  /* no run: no results */
  CHECK(setae_discrete_check_finite(NULL, disp, err, sizeof err) == SETAE_ERR_STATE);

  setae_scene_free(&disp);
  setae_scene_free(&force);
  const char *names[] = {"h.csv", "p.csv"};
  for (size_t k = 0; k < 2; k++) remove(at(names[k]));
  remove(dir);
  CHECK_DONE();
}
