/* Issue 19: AUTO runs the reduced engine wherever it applies, and where it does not it runs the
 * IDA engine and says why in one line (summary key method_note). A 70-term Prony series (more than
 * the reduced engine's 64; the times 1..10 are not fast enough to be merged) on a 13-pillar patch:
 * AUTO runs IDA with a note naming the 64-term limit; --method reduced is refused with the same
 * reason; a standard solid under AUTO runs the reduced engine with no note. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "setae/discrete.h"
#include "setae/error.h"
#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/scene.h"

static setae_scene *scene_with(setae_material *m) {
  setae_scene *sc = NULL;
  setae_protocol *p = NULL;
  int st = setae_scene_create(&sc);
  if (!st) st = setae_scene_set_material(sc, m);
  if (!st) st = setae_protocol_create_step_hold_retract(SETAE_CONTROL_DISPLACEMENT, 1, 2, 1, &p);
  setae_discrete_array da = {{1, 0.5, 1, 4, 4, SETAE_LATTICE_SQUARE, NAN},
                             {SETAE_BACKING_HALFSPACE, NAN, 0.5}, 9};
  if (!st) st = setae_scene_set_discrete(sc, &da);
  setae_punch pu = {SETAE_PUNCH_SPHERE, 100, NAN, NAN, NAN, 0, 0};
  if (!st) st = setae_scene_set_punch(sc, &pu);
  if (!st) st = setae_scene_set_protocol(sc, p);
  if (!st) st = setae_scene_set_adhesion_pc_force(sc, 0.05);
  if (!st) st = setae_scene_set_output(sc, 2, NAN);
  setae_protocol_free(&p);
  CHECK(st == SETAE_OK);
  if (st) setae_scene_free(&sc);
  return sc;
}

static void run_case(setae_material *m, setae_discrete_method method, int want_st,
                     setae_discrete_method want_method, const char *want_note) {
  setae_scene *sc = scene_with(m);
  if (!sc) return;
  setae_discrete *d = NULL;
  char msg[400];
  CHECK(setae_discrete_create(sc, &d, msg, sizeof msg) == SETAE_OK);
  if (d) {
    CHECK(setae_discrete_set_method(d, method) == SETAE_OK);
    int st = setae_discrete_run(d);
    const setae_discrete_summary *S = setae_discrete_get_summary(d);
    printf("method %d: status %d, %s%s\n", (int)method, st,
           S ? S->method_note : setae_discrete_message(d), S && !S->method_note[0] ? "(no note)" : "");
    CHECK(st == want_st);
    if (st == SETAE_OK && S) {
      CHECK(S->method == want_method);
      CHECK(want_note ? strstr(S->method_note, want_note) != NULL : S->method_note[0] == 0);
      CHECK(S->detach_events > 0);
    }
    if (st != SETAE_OK && want_note) CHECK(strstr(setae_discrete_message(d), want_note) != NULL);
  }
  setae_discrete_free(&d);
  setae_scene_free(&sc);
}

int main(void) {
  enum { NT = 70 };
  double g[NT], tau[NT];
  for (int i = 0; i < NT; i++) {
    g[i] = 0.5 / NT;
    tau[i] = pow(10.0, (double)i / (NT - 1)); /* 1 .. 10 */
  }
  setae_material *m70 = NULL, *ss = NULL;
  CHECK(setae_material_create_prony(NT, g, tau, &m70) == SETAE_OK);
  CHECK(setae_material_create_standard_solid(0.5, 1.0, &ss) == SETAE_OK);
  if (m70) {
    run_case(m70, SETAE_DISCRETE_AUTO, SETAE_OK, SETAE_DISCRETE_IDA, "at most 64 Prony terms, not 70");
    run_case(m70, SETAE_DISCRETE_REDUCED, SETAE_ERR_UNSUPPORTED, SETAE_DISCRETE_REDUCED,
             "at most 64 Prony terms, not 70");
  }
  if (ss) run_case(ss, SETAE_DISCRETE_AUTO, SETAE_OK, SETAE_DISCRETE_REDUCED, NULL);
  setae_material_free(&m70);
  setae_material_free(&ss);
  CHECK_DONE();
}
