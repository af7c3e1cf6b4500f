/* test_scene_keys.c: every numeric scene key can be swept and fitted (issue 21, "Results that
 * tell the truth"). The keys come from the scene reader's own table (sr_key_desc): each is either
 * a numeric key, named SECTION.KEY for setae_scene_set_param (sweep, fit) and setae_scene_edit
 * (the fitted scene), or listed below with the reason it is not a number to vary; a key of the
 * table in neither list fails. Each numeric key is set on a scene where it applies, read back
 * (set_param/get_param), written by the editor and read back from the edited text; the keys of
 * the fibrillar model (foundation.spacing, b, l, E_inf), punch.R and adhesion.Gc also change the
 * derived stiffness k_inf or the critical pressure p_c as the closed forms say (eqs. 11, 12, 23,
 * 63). A foundation.E_inf edit of a scene whose material comes from a file overrides the file's
 * modulus (the edited scene writes the material out). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "io/scene_load.h"
#include "io/scene_reader.h"
#include "setae/error.h"
#include "setae/fit.h"
#include "setae/io.h"
#include "setae/material.h"
#include "setae/scene.h"

/* the keys that are not numbers to vary, and why */
static const struct {
  const char *key, *why;
} not_numeric[] = {
    {"material.model", "a choice"},
    {"material.g", "a list (the spectrum; material.rho and material.tau for one term)"},
    {"material.file", "a file name"},
    {"material.E_inf", "the modulus of a material file: foundation.E_inf in the scene"},
    {"material.E_0", "the modulus of a material file: foundation.E_inf in the scene"},
    {"foundation.type", "a choice"},
    {"foundation.lattice", "a choice"},
    {"foundation.backing", "a choice"},
    {"foundation.patch", "a choice"},
    {"foundation.sites", "a file name"},
    {"punch.shape", "a choice"},
    {"protocol.type", "a choice"},
    {"protocol.control", "a choice"},
    {"protocol.points", "a list (a table protocol)"},
    {"protocol.shares", "a list (the phases' shares of a cyclic protocol's period; "
                        "protocol.frequency scales it)"},
    {"adhesion.law", "a choice"},
    {"adhesion.strength", "a choice"},
    {"units.length", "a unit name"},
    {"units.force", "a unit name"},
    {"units.time", "a unit name"},
    {"units.stress", "a unit name"},
};

#define MAT "[material]\nmodel = standard-solid\nrho = 0.25\ntau = 2\n"
#define GEOM "nu = 0.5\nb = 0.005\nl = 0.02\nspacing = 0.02\nlattice = square\n"
#define SHR "[protocol]\ntype = step-hold-retract\ndelta_max = 0.02\nt_hold = 20\nV = 0.002\n"
#define OUT "[output]\nn = 11\nt_stop = 40\n[solver]\nrtol = 1e-8\n"
#define DISC(extra) \
  "[foundation]\ntype = discrete\nE_inf = 1\n" GEOM "backing = none\n" extra

static const char *const scenes[] = {
    /* 0: fibrillar by its geometry, Schapery's Gc form */
    MAT "[foundation]\ntype = fibrillar\nE_inf = 1.0\n" GEOM "lambda_s = 0.01\n"
        "[punch]\nshape = sphere\nR = 5\n" SHR
        "[adhesion]\nlaw = schapery\nGc = 4e-5\nb = 0.005\nchi = 0.000254647909\n" OUT,
    /* 1: fibrillar by c0bar, the Gc form with its own b */
    MAT "[foundation]\ntype = fibrillar\nE_inf = 1.0\nc0bar = 0.013\n"
        "[punch]\nshape = sphere\nR = 5\n" SHR
        "[adhesion]\nlaw = schapery\nGc = 4e-5\nb = 0.005\nchi = 0.000254647909\n" OUT,
    /* 2: winkler, slp, force control */
    MAT "[foundation]\ntype = winkler\nk_inf = 2\n[punch]\nshape = sphere\nR = 5\n"
        "[protocol]\ntype = step-hold-retract\ncontrol = force\nQ_max = 0.5\nt_hold = 20\nV = "
        "0.01\n[adhesion]\nlaw = slp\ndl_max = 0.001\n" OUT,
    /* 3: discrete on a layer, a disc of given radius, Kendall's Gc, a tilted offset sphere */
    MAT "[foundation]\ntype = discrete\nE_inf = 1\n" GEOM "backing = layer\nH = 0.5\nradius = 0.1\n"
        "[punch]\nshape = sphere\nR = 5\nx0 = 0.001\ny0 = 0.002\ntilt_x = 0.001\ntilt_y = 0.002\n" SHR
        "[adhesion]\nlaw = schapery\nGc = 4e-5\n" OUT,
    /* 4: discrete rectangle, pc by the pillar force, Weibull strengths */
    MAT DISC("patch = rectangle\nnx = 5\nny = 4\n") "[punch]\nshape = flat\nradius_p = 0.05\n" SHR
        "[adhesion]\nlaw = pc\nP_c = 1e-5\nstrength = weibull\nm = 5\nseed = 7\n" OUT,
    /* 5: discrete, a cone, pc by the pressure, lognormal strengths */
    MAT DISC("radius = 0.1\n") "[punch]\nshape = cone\nhalf_angle = 1.2\n" SHR
        "[adhesion]\nlaw = pc\np_c = 0.01\nstrength = lognormal\ncv = 0.2\n" OUT,
    /* 6: discrete, a power punch */
    MAT DISC("radius = 0.1\n") "[punch]\nshape = power\nR = 5\nn = 4\n" SHR
        "[adhesion]\nlaw = pc\np_c = 0.01\n" OUT,
    /* issue 22, cyclic protocols (no t_stop: it would end a cycle): 7: to delta_min at V */
    MAT DISC("radius = 0.1\n") "[punch]\nshape = flat\nradius_p = 0.05\n"
        "[protocol]\ntype = cyclic\ncycles = 3\ndelta_max = 0.02\ndelta_min = 0.001\nV = 0.002\n"
        "t_hold = 5\nt_rest = 5\n[adhesion]\nlaw = pc\np_c = 0.01\n[output]\nn = 11\n",
    /* 8: by frequency and shares */
    MAT DISC("radius = 0.1\n") "[punch]\nshape = flat\nradius_p = 0.05\n"
        "[protocol]\ntype = cyclic\ncycles = 3\ndelta_max = 0.02\ndelta_min = 0.001\n"
        "frequency = 0.05\nshares = 0.2, 0.3, 0.2, 0.3\n[adhesion]\nlaw = pc\np_c = 0.01\n"
        "[output]\nn = 11\n",
    /* 9: to full detachment under force control */
    MAT DISC("radius = 0.1\n") "[punch]\nshape = flat\nradius_p = 0.05\n"
        "[protocol]\ntype = cyclic\ncontrol = force\ncycles = 2\nQ_max = 1e-4\n"
        "t_approach = 5\nt_hold = 5\nV = 0.002\nt_rest = 5\n[adhesion]\nlaw = pc\np_c = 0.01\n"
        "[output]\nn = 11\n",
};
enum { NSCENES = sizeof scenes / sizeof scenes[0] };

static int is_integer_key(const char *k) {
  return !strcmp(k, "foundation.nx") || !strcmp(k, "foundation.ny") || !strcmp(k, "output.n") ||
         !strcmp(k, "adhesion.seed") || !strcmp(k, "protocol.cycles");
}

/* the value to set: a different one in range */
static double new_value(const char *key, double v0) {
  if (is_integer_key(key)) return v0 + 1;
  if (!strcmp(key, "material.rho")) return 0.3;
  if (!strcmp(key, "foundation.nu")) return 0.4;
  if (!strcmp(key, "punch.half_angle")) return 1.1;
  if (!strcmp(key, "solver.rtol")) return 1e-9;
  if (v0 == 0) return 0.0005;
  return v0 * 1.25;
}

/* key set on scene i: by set_param and by the editor; 1 if it applies there */
static int try_key(const char *key, int i) {
  char err[600];
  setae_scene *sc = NULL;
  const char *text = scenes[i];
  CHECK(setae_scene_load_mem("k.ini", text, strlen(text), &sc, err, sizeof err) == SETAE_OK);
  if (!sc) {
    printf("scene %d: %s\n", i, err);
    return 0;
  }
  double v0 = NAN, v1, got = NAN;
  if (setae_scene_get_param(sc, key, &v0, NULL, 0) != SETAE_OK) {
    setae_scene_free(&sc);
    return 0;
  }
  v1 = new_value(key, v0);
  int st = setae_scene_set_param(sc, key, v1, err, sizeof err);
  if (st) printf("%s on scene %d: %s\n", key, i, err);
  CHECK(st == SETAE_OK);
  CHECK(setae_scene_get_param(sc, key, &got, NULL, 0) == SETAE_OK);
  /* exact, but a cyclic protocol's V and frequency are read back from its phases' lengths
   * ((delta_max - delta_min)/t_approach, 1/period): to a few ulps */
  int derived_back = !strcmp(key, "protocol.V") || !strcmp(key, "protocol.frequency");
  if (!(derived_back ? fabs(got - v1) <= 4e-16 * fabs(v1) : got == v1)) {
    printf("%s on scene %d: set %.17g, read back %.17g\n", key, i, v1, got);
    CHECK(0);
  }
  setae_scene_free(&sc);
  /* the editor: the edited text loads and gives v1 */
  char *out = NULL;
  size_t len = 0;
  st = setae_scene_edit_mem("k.ini", text, strlen(text), NULL, 1, &key, &v1, &out, &len, err,
                            sizeof err);
  if (st) printf("edit %s on scene %d: %s\n", key, i, err);
  CHECK(st == SETAE_OK);
  if (!st) {
    CHECK(setae_scene_load_mem("k.ini", out, len, &sc, err, sizeof err) == SETAE_OK);
    got = NAN;
    if (sc) CHECK(setae_scene_get_param(sc, key, &got, NULL, 0) == SETAE_OK);
    CHECK(fabs(got - v1) <= 1e-14 * fabs(v1) && got != v0);
    setae_scene_free(&sc);
  }
  free(out);
  return 1;
}

/* k_inf = E_inf/(c0 A_e), c0 = l/(pi b^2 (1 - nu^2)) + 1/lambda_s (eqs. 11, 12, 19, 23) */
static double k_inf_of(double E, double nu, double b, double l, double s, double lambda_s) {
  return E / ((l / (3.14159265358979323846 * b * b * (1 - nu * nu)) + 1 / lambda_s) * s * s);
}

/* the derived stiffness and pressure of scene 0 after key = v (p_c = sqrt(b E_inf Gc/chi)) */
static void derived(const char *key, double v, double k_want, double pc_want, double R_want) {
  setae_scene *sc = NULL;
  char err[400];
  CHECK(setae_scene_load_mem("k.ini", scenes[0], strlen(scenes[0]), &sc, err, sizeof err) == 0);
  if (!sc) return;
  CHECK(setae_scene_set_param(sc, key, v, err, sizeof err) == SETAE_OK);
  CHECK_CLOSE(setae_scene_k_inf(sc), k_want, 1e-13);
  CHECK_CLOSE(setae_scene_p_c(sc), pc_want, 1e-13);
  CHECK_CLOSE(setae_scene_R(sc), R_want, 1e-15);
  setae_scene_free(&sc);
}

/* foundation.E_inf edited on models/fibrillar_pdms_file.ini, whose material (and modulus
 * 1.5 N/mm^2) comes from materials/pdms_8term.ini: the edited value wins, the spectrum stays */
static void material_file_override(const char *models) {
  char path[4096], err[600];
  snprintf(path, sizeof path, "%s/fibrillar_pdms_file.ini", models);
  setae_scene *sc0 = NULL, *sc = NULL;
  CHECK(setae_scene_load(path, &sc0, err, sizeof err) == SETAE_OK);
  if (!sc0) {
    printf("%s\n", err);
    return;
  }
  double E = NAN;
  CHECK(setae_scene_get_param(sc0, "foundation.E_inf", &E, NULL, 0) == SETAE_OK && E == 1.5);
  const char *key = "foundation.E_inf";
  const double v = 2.25;
  char *out = NULL;
  size_t len = 0;
  int st = setae_scene_edit(path, "fitted", 1, &key, &v, &out, &len, err, sizeof err);
  if (st) printf("edit: %s\n", err);
  CHECK(st == SETAE_OK);
  if (!st) CHECK(setae_scene_load_mem(path, out, len, &sc, err, sizeof err) == SETAE_OK);
  if (sc) {
    CHECK(setae_scene_get_param(sc, key, &E, NULL, 0) == SETAE_OK && E == v);
    const setae_material *a = setae_scene_material(sc0), *b = setae_scene_material(sc);
    CHECK(setae_material_nterms(a) == setae_material_nterms(b));
    for (size_t i = 0; i < setae_material_nterms(a); i++) {
      CHECK(setae_material_g(a)[i] == setae_material_g(b)[i]);
      CHECK(setae_material_tau(a)[i] == setae_material_tau(b)[i]);
    }
    CHECK(strstr(out, "# file = materials/pdms_8term.ini") != NULL);
  }
  /* and in memory, as a sweep sets it */
  CHECK(setae_scene_set_param(sc0, key, v, err, sizeof err) == SETAE_OK);
  CHECK(setae_scene_get_param(sc0, key, &E, NULL, 0) == SETAE_OK && E == v);
  free(out);
  setae_scene_free(&sc);
  setae_scene_free(&sc0);
}

int main(int argc, char **argv) {
  material_file_override(argc > 1 ? argv[1] : "models");
  int nnum = 0;
  for (int k = 0; k < K_COUNT; k++) {
    char key[64];
    snprintf(key, sizeof key, "%s.%s", sr_section_desc[sr_key_desc[k].section].name,
             sr_key_desc[k].name);
    int excluded = 0;
    for (size_t j = 0; j < sizeof not_numeric / sizeof not_numeric[0]; j++)
      excluded |= !strcmp(not_numeric[j].key, key);
    if (excluded) continue;
    int applied = 0;
    for (int i = 0; i < NSCENES; i++) applied += try_key(key, i);
    printf("%-22s set and edited on %d scene(s)\n", key, applied);
    CHECK(applied > 0); /* a numeric key of the reader that no scene can vary */
    nnum++;
  }
  printf("%d numeric keys\n", nnum);
  CHECK(nnum >= 38);

  /* the fibrillar model's keys, punch.R and adhesion.Gc change what the closed forms say */
  const double E = 1, nu = 0.5, b = 0.005, l = 0.02, s = 0.02, ls = 0.01, R = 5;
  const double Gc = 4e-5, chi = 0.000254647909;
  derived("foundation.spacing", 0.03, k_inf_of(E, nu, b, l, 0.03, ls), sqrt(b * E * Gc / chi), R);
  derived("foundation.l", 0.04, k_inf_of(E, nu, b, 0.04, s, ls), sqrt(b * E * Gc / chi), R);
  derived("foundation.E_inf", 2, k_inf_of(2, nu, b, l, s, ls), sqrt(b * 2 * Gc / chi), R);
  /* b is the Gc form's pillar radius too ([adhesion] b = [foundation] b) */
  derived("foundation.b", 0.006, k_inf_of(E, nu, 0.006, l, s, ls), sqrt(0.006 * E * Gc / chi), R);
  derived("punch.R", 7, k_inf_of(E, nu, b, l, s, ls), sqrt(b * E * Gc / chi), 7);
  derived("adhesion.Gc", 8e-5, k_inf_of(E, nu, b, l, s, ls), sqrt(b * E * 8e-5 / chi), R);
  CHECK_DONE();
}
