/* testkit.h: small helpers shared by the test programs (test-only): an allocation that stops the
 * test when memory runs out, a reproducible uniform random number generator, and the reference
 * scene of the solver and output tests. */
#ifndef SETAE_TEST_TESTKIT_H
#define SETAE_TEST_TESTKIT_H

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "setae/scene.h"

static const double PI = 3.14159265358979323846;

/* malloc that never returns NULL (a failed allocation ends the test with status 2) */
static inline void *xmalloc(size_t n) {
  void *p = malloc(n ? n : 1);
  if (!p) {
    fprintf(stderr, "out of memory in the test\n");
    exit(2);
  }
  return p;
}

/* xorshift64*, uniform in [0, 1); a test may reseed rng_state */
static uint64_t rng_state = 88172645463325252ull;
static inline double urand(void) {
  rng_state ^= rng_state >> 12;
  rng_state ^= rng_state << 25;
  rng_state ^= rng_state >> 27;
  return (double)((rng_state * 2685821657736338717ull) >> 11) * (1.0 / 9007199254740992.0);
}

/* Winkler k_inf = 0.01, sphere R = 5, step-hold-retract to delta 0.1 held to t = 10 and
 * retracted at V = 0.02, SLP with dl_max = 0.05, standard solid rho = 0.1, tau = 1 (NULL if the
 * library refuses any part) */
static inline setae_scene *winkler_slp_scene(void) {
  setae_scene *sc = NULL;
  setae_material *m = NULL;
  setae_protocol *p = NULL;
  int st = setae_scene_create(&sc);
  if (!st) st = setae_material_create_standard_solid(0.1, 1.0, &m);
  if (!st) st = setae_protocol_create_step_hold_retract(SETAE_CONTROL_DISPLACEMENT, 0.1, 10, 0.02, &p);
  if (!st) st = setae_scene_set_material(sc, m);
  if (!st) st = setae_scene_set_winkler(sc, 0.01);
  if (!st) st = setae_scene_set_sphere(sc, 5);
  if (!st) st = setae_scene_set_protocol(sc, p);
  if (!st) st = setae_scene_set_adhesion_slp(sc, 0.05);
  setae_material_free(&m);
  setae_protocol_free(&p);
  if (st) setae_scene_free(&sc);
  return sc;
}

#endif
