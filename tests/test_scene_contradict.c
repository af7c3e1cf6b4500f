/* test_scene_contradict.c: contradictory inputs are errors (issue 21, "Results that tell the
 * truth"): [adhesion] b (the pillar radius of Schapery's Gc form, eq. 53) different from
 * [foundation] b is refused with one line naming the file, the line, the key and what was
 * expected; the same number loads; left out, [adhesion] b is the foundation's. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "setae/error.h"
#include "io/scene_load.h"
#include "setae/io.h"
#include "setae/scene.h"

/* models/schapery_standard_solid.ini with [adhesion] b as given (NULL: no b line), and the
 * foundation by its geometry (c0bar = 0) or by c0bar (E_inf = 1 and the same c0bar). */
static int load(const char *b_adh, int c0bar, setae_scene **sc, char *err, size_t errlen) {
  char text[2048];
  char bline[64] = "";
  if (b_adh) snprintf(bline, sizeof bline, "b = %s\n", b_adh);
  snprintf(text, sizeof text,
           "[material]\nmodel = standard-solid\nrho = 0.25\ntau = 2\n"
           "[foundation]\ntype = fibrillar\nE_inf = 1.0\n%s"
           "[punch]\nshape = sphere\nR = 5\n"
           "[protocol]\ntype = step-hold-retract\ndelta_max = 0.02\nt_hold = 20\nV = 0.002\n"
           "[adhesion]\nlaw = schapery\nGc = 4e-5\n%schi = 0.000254647909\n"
           "[output]\nn = 11\n",
           c0bar ? "c0bar = 0.013\n" : "nu = 0.5\nb = 0.005\nl = 0.02\nspacing = 0.02\nlattice = square\n",
           bline);
  return setae_scene_load_mem("gc.ini", text, strlen(text), sc, err, errlen);
}

int main(void) {
  char err[512];
  setae_scene *sc = NULL;
  /* the same radius: loads, p_c = sqrt(b E_inf Gc/chi) (eq. 63) */
  const double pc = sqrt(0.005 * 1.0 * 4e-5 / 0.000254647909);
  CHECK(load("0.005", 0, &sc, err, sizeof err) == SETAE_OK);
  if (sc) CHECK_CLOSE(setae_scene_p_c(sc), pc, 1e-14);
  setae_scene_free(&sc);
  CHECK(load("5e-3", 0, &sc, err, sizeof err) == SETAE_OK); /* the same number, other text */
  setae_scene_free(&sc);
  /* a different radius: refused at [adhesion] b (line 24 of the text), naming both values */
  int st = load("0.006", 0, &sc, err, sizeof err);
  printf("b = 0.006: %s\n", err);
  CHECK(st == SETAE_ERR_INVALID && sc == NULL);
  CHECK(strncmp(err, "gc.ini:24: [adhesion] b: expected ", 34) == 0);
  CHECK(strstr(err, "[foundation] b = 0.005 (line 9)") != NULL);
  CHECK(strstr(err, "got '0.006'") != NULL);
  CHECK(strchr(err, '\n') == NULL);
  /* a relative difference of 1e-9 is a contradiction too; 1e-13 is the same number */
  CHECK(load("0.005000000005", 0, &sc, err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(load("0.0050000000000005", 0, &sc, err, sizeof err) == SETAE_OK);
  setae_scene_free(&sc);
  /* no [adhesion] b: the foundation's radius */
  CHECK(load(NULL, 0, &sc, err, sizeof err) == SETAE_OK);
  if (sc) CHECK_CLOSE(setae_scene_p_c(sc), pc, 1e-14);
  setae_scene_free(&sc);
  /* a foundation by c0bar has no pillar radius: [adhesion] b is its own, and required */
  CHECK(load("0.006", 1, &sc, err, sizeof err) == SETAE_OK);
  if (sc) CHECK_CLOSE(setae_scene_p_c(sc), sqrt(0.006 * 4e-5 / 0.000254647909), 1e-14);
  setae_scene_free(&sc);
  st = load(NULL, 1, &sc, err, sizeof err);
  printf("c0bar, no b: %s\n", err);
  CHECK(st != SETAE_OK && strstr(err, "[adhesion] b: missing required key") != NULL);
  CHECK_DONE();
}
