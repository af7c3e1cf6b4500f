/* run.h: the tail shared by the validation tests' run helpers: runs the solver if the set-up
 * succeeded, reports a failure on stderr (the solver's own message), frees the protocol and
 * the scene, and returns the solver (NULL on failure). */
#ifndef SETAE_TEST_RUN_H
#define SETAE_TEST_RUN_H
#include <stdio.h>

#include "setae/error.h"
#include "setae/protocol.h"
#include "setae/scene.h"
#include "setae/solver.h"

static setae_solver *finish_run(int st, setae_solver *sv, setae_protocol **p, setae_scene **sc) {
  st = st ? st : setae_solver_run(sv);
  if (st) {
    fprintf(stderr, "run failed: %s %s\n", setae_strerror(st), sv ? setae_solver_message(sv) : "");
    setae_solver_free(&sv);
  }
  setae_protocol_free(p);
  setae_scene_free(sc);
  return sv;
}
#endif
