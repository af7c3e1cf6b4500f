/* test_scene_material_file.c (issue 21): [material] file = PATH and [units]. The expected moduli
 * are unit arithmetic by hand: 1.5e6 Pa = 1.5 N/mm^2 = 1.5 uN/um^2 = 1.5e6 N/m^2; tau = 2500 ms =
 * 2.5 s. Every bad input is one FILE:LINE message naming its key (and both lines where two
 * disagree), and no scene. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "setae/error.h"
#include "setae/io.h"
#include "setae/material.h"
#include "setae/scene.h"

static char dir[64];
static const char *at(const char *name) {
  static char buf[4][512];
  static int k;
  k = (k + 1) % 4;
  snprintf(buf[k], sizeof buf[k], "%s/%s", dir, name);
  return buf[k];
}
static void put(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  if (f) {
    fputs(text, f);
    fclose(f);
  }
}

/* the rest of a fibrillar scene after [foundation] type (E_inf given by the caller or the file) */
#define REST                                                                                 \
  "nu = 0.5\nb = 0.005\nl = 0.02\nspacing = 0.02\nlattice = square\n[punch]\nshape = sphere\n" \
  "R = 5\n[protocol]\ntype = step-hold-retract\ndelta_max = 0.02\nt_hold = 20\nV = 0.002\n"   \
  "[adhesion]\nlaw = none\n[output]\nn = 11\n"

/* the material file in Pa and ms: E_0 = E_inf/rho = 3 E_inf (g sum 2) */
#define MAT_PA                                                                               \
  "# a material in Pa and ms\n[material]\nmodel = prony\ng = 1.5, 0.5\ntau = 2500, 40\n"    \
  "E_inf = 1.5e6\n[units]\ntime = ms\nstress = Pa\n"

static double scene_E_inf(const setae_scene *s) {
  setae_fibrillar_derived d;
  return setae_scene_fibrillar(s, &d) == SETAE_OK ? d.E_inf : NAN;
}

/* loads scene text (written to dir/sub/scene.ini) */
static int load(const char *text, setae_scene **sc, char *err, size_t n) {
  put(at("sub/scene.ini"), text);
  return setae_scene_load(at("sub/scene.ini"), sc, err, n);
}

static void good(void) {
  char err[1024];
  setae_scene *sc = NULL;
  put(at("sub/m/pa.ini"), MAT_PA);
  /* mm, N, s: E_inf 1.5 N/mm^2, tau in s, relative to the scene's folder */
  int st = load("[units]\nlength = mm\nforce = N\ntime = s\n[material]\nfile = m/pa.ini\n"
                "[foundation]\ntype = fibrillar\n" REST,
                &sc, err, sizeof err);
  CHECK(st == SETAE_OK);
  if (!st) {
    CHECK_CLOSE(scene_E_inf(sc), 1.5, 1e-15);
    const setae_material *m = setae_scene_material(sc);
    CHECK(setae_material_nterms(m) == 2);
    const double *tau = setae_material_tau(m);
    CHECK_CLOSE(tau[0] > tau[1] ? tau[0] : tau[1], 2.5, 1e-15);
    CHECK_CLOSE(tau[0] > tau[1] ? tau[1] : tau[0], 0.04, 1e-15);
    const char *L, *F, *T;
    CHECK(setae_scene_units(sc, &L, &F, &T) == 1 && !strcmp(L, "mm") && !strcmp(F, "N") &&
          !strcmp(T, "s"));
  } else {
    fprintf(stderr, "%s\n", err);
  }
  setae_scene_free(&sc);
  /* um, uN, ms: uN/um^2 = 1e6 Pa; stress named and consistent; E_inf repeated, the same */
  st = load("[units]\nlength = um\nforce = uN\ntime = ms\nstress = MPa\n[material]\n"
            "file = m/pa.ini\n[foundation]\ntype = fibrillar\nE_inf = 1.5\n" REST,
            &sc, err, sizeof err);
  CHECK(st == SETAE_OK);
  if (!st) CHECK_CLOSE(setae_material_tau(setae_scene_material(sc))[0] +
                           setae_material_tau(setae_scene_material(sc))[1], 2540, 1e-15);
  setae_scene_free(&sc);
  /* m, N: the modulus stays in Pa; E_0 instead of E_inf: E_inf = rho E_0 */
  put(at("sub/e0.ini"), "[material]\nmodel = prony\ng = 1.5, 0.5\ntau = 2.5, 0.04\n"
                        "E_0 = 4.5e6\n[units]\nlength = m\nforce = N\ntime = s\n");
  st = load("[units]\nlength = m\nforce = N\ntime = s\n[material]\nfile = e0.ini\n"
            "[foundation]\ntype = fibrillar\n" REST,
            &sc, err, sizeof err);
  CHECK(st == SETAE_OK);
  if (!st) CHECK_CLOSE(scene_E_inf(sc), 1.5e6, 1e-15);
  setae_scene_free(&sc);
  /* no units on either side: the numbers as they are (the default, consistent units) */
  put(at("sub/plain.ini"), "[material]\nmodel = standard-solid\nrho = 0.25\ntau = 2\nE_inf = 3\n");
  st = load("[material]\nfile = plain.ini\nmodel = standard-solid\n[foundation]\n"
            "type = fibrillar\n" REST,
            &sc, err, sizeof err);
  CHECK(st == SETAE_OK);
  if (!st) {
    CHECK_CLOSE(scene_E_inf(sc), 3, 0);
    CHECK(setae_scene_units(sc, NULL, NULL, NULL) == 0);
  }
  setae_scene_free(&sc);
  /* compare's loader: the times in the scene's unit when both name theirs, else as written */
  st = load("[units]\nlength = mm\nforce = N\ntime = s\n[material]\nfile = m/pa.ini\n"
            "[foundation]\ntype = fibrillar\n" REST,
            &sc, err, sizeof err);
  setae_material *m1 = NULL, *m2 = NULL;
  CHECK(st == SETAE_OK && setae_material_load_for(at("sub/m/pa.ini"), sc, &m1, err, sizeof err) ==
                              SETAE_OK);
  CHECK(setae_material_load(at("sub/m/pa.ini"), &m2, err, sizeof err) == SETAE_OK);
  if (m1 && m2) {
    const double *t1 = setae_material_tau(m1), *t2 = setae_material_tau(m2);
    CHECK_CLOSE(t1[0] + t1[1], 2.54, 1e-15);
    CHECK_CLOSE(t2[0] + t2[1], 2540, 1e-15);
  }
  setae_material_free(&m1);
  setae_material_free(&m2);
  setae_scene_free(&sc);
  /* the shipped example */
  char ex[600];
  const char *models = getenv("SETAE_MODELS");
  snprintf(ex, sizeof ex, "%s/fibrillar_pdms_file.ini", models ? models : "models");
  st = setae_scene_load(ex, &sc, err, sizeof err);
  CHECK(st == SETAE_OK);
  if (!st) CHECK_CLOSE(scene_E_inf(sc), 1.5, 1e-15);
  else fprintf(stderr, "%s\n", err);
  setae_scene_free(&sc);
}

typedef struct {
  const char *scene; /* the text of dir/sub/scene.ini */
  int status;
  const char *want[3]; /* each expected in the message */
} bad;

static void bads(void) {
  put(at("sub/nest.ini"), "[material]\nfile = m/pa.ini\n");
  put(at("sub/self.ini"), "[units]\nlength = mm\nforce = N\ntime = s\n[material]\n"
                          "file = self.ini\n");
  put(at("sub/mpa_bad.ini"), "[material]\nmodel = standard-solid\nrho = 0.25\ntau = 2\n"
                             "E_inf = 1\nE_0 = 5\n");
  put(at("sub/nostress.ini"), "[material]\nmodel = standard-solid\nrho = 0.25\ntau = 2\n"
                              "E_inf = 1\n[units]\ntime = s\n");
  const bad cases[] = {
      {"[units]\nlength = mm\nforce = N\ntime = s\n[material]\nfile = nothere.ini\n"
       "[foundation]\ntype = fibrillar\n" REST,
       SETAE_ERR_IO, {"scene.ini:6: [material] file: cannot open", "nothere.ini"}},
      {"[material]\nfile = nest.ini\n[foundation]\ntype = fibrillar\n" REST,
       SETAE_ERR_PARSE, {"nest.ini:2: [material] file", "may not name another", "scene.ini:2"}},
      {"[units]\nlength = mm\nforce = N\ntime = s\n[material]\nfile = self.ini\n"
       "[foundation]\ntype = fibrillar\n" REST,
       SETAE_ERR_PARSE, {"self.ini:6: [material] file", "may not name another"}},
      /* E_inf in both, different: both places named */
      {"[units]\nlength = mm\nforce = N\ntime = s\n[material]\nfile = m/pa.ini\n"
       "[foundation]\ntype = fibrillar\nE_inf = 2\n" REST,
       SETAE_ERR_INVALID, {"scene.ini:9: [foundation] E_inf: '2' contradicts", "pa.ini:6"}},
      /* a [material] key in both, different */
      {"[units]\nlength = mm\nforce = N\ntime = s\n[material]\nfile = m/pa.ini\nmodel = "
       "standard-solid\n[foundation]\ntype = fibrillar\n" REST,
       SETAE_ERR_INVALID, {"scene.ini:7: [material] model", "pa.ini:3", "identical"}},
      {"[units]\nlength = mm\nforce = N\ntime = s\n[material]\nfile = m/pa.ini\nrho = 0.5\n"
       "[foundation]\ntype = fibrillar\n" REST,
       SETAE_ERR_PARSE, {"scene.ini:7: [material] rho: not set by the material file"}},
      /* the units: named on one side only, inconsistent, unknown, incomplete */
      {"[material]\nfile = m/pa.ini\n[foundation]\ntype = fibrillar\n" REST,
       SETAE_ERR_INVALID, {"scene.ini:2: [material] file", "expected a [units] section"}},
      {"[units]\nlength = mm\nforce = N\ntime = s\n[material]\nfile = plain.ini\n"
       "[foundation]\ntype = fibrillar\n" REST,
       SETAE_ERR_INVALID, {"scene.ini:6: [material] file", "without one"}},
      {"[units]\nlength = mm\nforce = N\ntime = s\nstress = Pa\n[material]\nfile = m/pa.ini\n"
       "[foundation]\ntype = fibrillar\n" REST,
       SETAE_ERR_INVALID, {"scene.ini:5: [units] stress: expected force/length^2", "cannot be made"}},
      {"[units]\nlength = inch\nforce = N\ntime = s\n[material]\nfile = m/pa.ini\n"
       "[foundation]\ntype = fibrillar\n" REST,
       SETAE_ERR_PARSE, {"scene.ini:2: [units] length: expected m, cm, mm"}},
      {"[units]\nlength = mm\ntime = s\n[material]\nfile = m/pa.ini\n"
       "[foundation]\ntype = fibrillar\n" REST,
       SETAE_ERR_PARSE, {"scene.ini:1: [units] force: missing required key"}},
      {"[material]\nfile = mpa_bad.ini\n[foundation]\ntype = fibrillar\n" REST,
       SETAE_ERR_INVALID, {"mpa_bad.ini:6: [material] E_0: expected E_inf/rho = 4", "line 5"}},
      {"[units]\nlength = mm\nforce = N\ntime = s\n[material]\nfile = nostress.ini\n"
       "[foundation]\ntype = fibrillar\n" REST,
       SETAE_ERR_PARSE, {"nostress.ini:6: [units] stress: missing required key"}},
      {"[material]\nfile =\n[foundation]\ntype = fibrillar\n" REST,
       SETAE_ERR_PARSE, {"scene.ini:2: [material] file: expected a file name"}},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    char err[1024] = "";
    setae_scene *sc = NULL;
    int st = load(cases[i].scene, &sc, err, sizeof err);
    int ok = st == cases[i].status && !sc && !strchr(err, '\n');
    for (int j = 0; j < 3 && cases[i].want[j]; j++) ok &= strstr(err, cases[i].want[j]) != NULL;
    if (!ok) fprintf(stderr, "case %zu: status %d, message '%s'\n", i, st, err);
    CHECK(ok);
    setae_scene_free(&sc);
  }
}

int main(int argc, char **argv) {
  if (argc > 1) setenv("SETAE_MODELS", argv[1], 1);
  snprintf(dir, sizeof dir, "/tmp/setae_units_XXXXXX");
  if (!mkdtemp(dir)) return 1;
  mkdir(at("sub"), 0700);
  mkdir(at("sub/m"), 0700);
  good();
  bads();
  const char *files[] = {"sub/m/pa.ini", "sub/scene.ini", "sub/e0.ini", "sub/plain.ini",
                         "sub/nest.ini", "sub/self.ini", "sub/mpa_bad.ini", "sub/nostress.ini"};
  for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) remove(at(files[i]));
  rmdir(at("sub/m"));
  rmdir(at("sub"));
  rmdir(dir);
  CHECK_DONE();
}
