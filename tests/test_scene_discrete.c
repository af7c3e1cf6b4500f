/* test_scene_discrete.c: the scene of the discrete pillar-array engine (issue 10): the setters and
 * getters of the array, the punch shapes and the pillar-force laws (values by hand), the check's
 * rules for discrete and homogenized scenes, and the scene file's [foundation] type = discrete,
 * [punch] shapes and [adhesion] P_c: good files of each backing and shape read back through the
 * getters, and every bad input reported at its own line and key. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "io/scene_load.h"
#include "scene/scene_impl.h"
#include "setae/error.h"
#include "setae/io.h"
#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/scene.h"
#include "setae/solver.h"

static const double pi = 3.14159265358979323846;

/* Writes the path of tests/inputs/<name>, found next to this source file, into buf. */
static void input_path(char *buf, size_t n, const char *name) {
  const char *file = __FILE__;
  const char *slash = strrchr(file, '/');
  if (slash)
    snprintf(buf, n, "%.*s/inputs/%s", (int)(slash - file), file, name);
  else
    snprintf(buf, n, "inputs/%s", name);
}

/* Loads tests/inputs/<name>; NULL (reported) on failure. */
static setae_scene *load_input(const char *name) {
  char path[1024], err[512];
  setae_scene *s = NULL;
  input_path(path, sizeof path, name);
  int rc = setae_scene_load(path, &s, err, sizeof err);
  if (rc != SETAE_OK) fprintf(stderr, "%s: %s\n", name, err);
  CHECK(rc == SETAE_OK && s != NULL);
  return s;
}

/* ---- the API ---------------------------------------------------------------------------------- */

static setae_discrete_array array_ok(void) {
  setae_discrete_array d;
  d.array = (setae_fibril_array){1, 0.5, 1, 4, 4, SETAE_LATTICE_SQUARE, NAN};
  d.backing = (setae_backing_spec){SETAE_BACKING_HALFSPACE, NAN, NAN};
  d.radius = 40;
  return d;
}

/* A scene with every part set: material, the discrete array d, a sphere, the table (t, v). */
static setae_scene *scene_with(const setae_discrete_array *d, setae_control c, size_t n,
                               const double t[], const double v[]) {
  setae_scene *s = NULL;
  setae_material *m = NULL;
  setae_protocol *p = NULL;
  CHECK(setae_scene_create(&s) == SETAE_OK);
  CHECK(setae_material_create_standard_solid(0.5, 1, &m) == SETAE_OK);
  CHECK(setae_protocol_create_table(c, n, t, v, &p) == SETAE_OK);
  CHECK(setae_scene_set_material(s, m) == SETAE_OK);
  CHECK(setae_scene_set_discrete(s, d) == SETAE_OK);
  CHECK(setae_scene_set_sphere(s, 200) == SETAE_OK);
  CHECK(setae_scene_set_protocol(s, p) == SETAE_OK);
  setae_material_free(&m);
  setae_protocol_free(&p);
  return s;
}

static void test_discrete_setter(void) {
  setae_scene *s = NULL;
  CHECK(setae_scene_create(&s) == SETAE_OK);
  setae_discrete_array d = array_ok(), out;
  CHECK(setae_scene_discrete(s, &out) == SETAE_ERR_STATE); /* winkler until set */
  /* refused: each changes nothing */
  setae_discrete_array bad = d;
  bad.array.spacing = 2; /* = 2b */
  CHECK(setae_scene_set_discrete(s, &bad) == SETAE_ERR_INVALID);
  bad = d;
  bad.radius = 0;
  CHECK(setae_scene_set_discrete(s, &bad) == SETAE_ERR_INVALID);
  bad.radius = -1;
  CHECK(setae_scene_set_discrete(s, &bad) == SETAE_ERR_INVALID);
  bad.radius = INFINITY;
  CHECK(setae_scene_set_discrete(s, &bad) == SETAE_ERR_INVALID);
  bad = d;
  bad.backing.type = (setae_backing)7;
  CHECK(setae_scene_set_discrete(s, &bad) == SETAE_ERR_INVALID);
  bad.backing.type = SETAE_BACKING_LAYER; /* H NaN */
  CHECK(setae_scene_set_discrete(s, &bad) == SETAE_ERR_INVALID);
  bad.backing.H = 0;
  CHECK(setae_scene_set_discrete(s, &bad) == SETAE_ERR_INVALID);
  bad = d;
  bad.array.nu = 0.6;
  CHECK(setae_scene_set_discrete(s, &bad) == SETAE_ERR_INVALID);
  CHECK(setae_scene_set_discrete(s, NULL) == SETAE_ERR_INVALID);
  CHECK(setae_scene_foundation(s) == SETAE_FOUNDATION_WINKLER);
  CHECK(isnan(setae_scene_k_inf(s)));

  /* a half-space: H and nu come back NaN whatever was given; the derived k_inf of eq. 23 */
  d.backing.H = 3;
  d.backing.nu = 0.1;
  CHECK(setae_scene_set_discrete(s, &d) == SETAE_OK);
  CHECK(setae_scene_foundation(s) == SETAE_FOUNDATION_DISCRETE);
  CHECK(setae_scene_discrete(s, &out) == SETAE_OK);
  CHECK(out.backing.type == SETAE_BACKING_HALFSPACE && isnan(out.backing.H) &&
        isnan(out.backing.nu));
  CHECK(out.radius == 40 && out.array.E_inf == 1 && out.array.b == 1 && out.array.l == 4 &&
        out.array.spacing == 4 && out.array.nu == 0.5 && isnan(out.array.lambda_s));
  const double lf = pi * 1 * (1 - 0.25) / 4, c0 = 1 / lf + 1 / 2.0;
  CHECK_CLOSE(setae_scene_k_inf(s), 1 / (c0 * 16), 1e-14);
  setae_fibrillar_derived fd;
  CHECK(setae_scene_fibrillar(s, &fd) == SETAE_ERR_STATE); /* the homogenized getter */

  /* a layer: H kept, nu that of the pillars; radius NaN (automatic) */
  d.backing = (setae_backing_spec){SETAE_BACKING_LAYER, 20, 0.1};
  d.radius = NAN;
  CHECK(setae_scene_set_discrete(s, &d) == SETAE_OK);
  CHECK(setae_scene_discrete(s, &out) == SETAE_OK);
  CHECK(out.backing.type == SETAE_BACKING_LAYER && out.backing.H == 20 &&
        out.backing.nu == 0.5 && isnan(out.radius));

  /* the clone is deep and equal */
  setae_scene *c = setae_scene_clone(s);
  CHECK(c != NULL);
  if (c) {
    CHECK(setae_scene_discrete(c, &out) == SETAE_OK && out.backing.H == 20);
    setae_scene_free(&c);
  }
  /* another foundation replaces it */
  CHECK(setae_scene_set_winkler(s, 2) == SETAE_OK);
  CHECK(setae_scene_discrete(s, &out) == SETAE_ERR_STATE);
  setae_scene_free(&s);
}

static void test_punch(void) {
  setae_scene *s = NULL;
  setae_punch p;
  CHECK(setae_scene_create(&s) == SETAE_OK);
  CHECK(setae_scene_punch(s, &p) == SETAE_ERR_STATE);
  CHECK(setae_scene_punch(s, NULL) == SETAE_ERR_INVALID);
  CHECK(setae_scene_set_sphere(s, 7) == SETAE_OK);
  CHECK(setae_scene_punch(s, &p) == SETAE_OK);
  CHECK(p.shape == SETAE_PUNCH_SPHERE && p.R == 7 && p.x0 == 0 && p.y0 == 0 &&
        isnan(p.radius_p) && isnan(p.half_angle) && isnan(p.n));

  /* refused: each changes nothing */
  const setae_punch bad[] = {
      {SETAE_PUNCH_SPHERE, 0, NAN, NAN, NAN, 0, 0},
      {SETAE_PUNCH_SPHERE, 1, NAN, NAN, NAN, NAN, 0},
      {SETAE_PUNCH_SPHERE, 1, NAN, NAN, NAN, 0, INFINITY},
      {SETAE_PUNCH_SPHERE, 1, NAN, NAN, NAN, 1e-70, 0},
      {SETAE_PUNCH_FLAT, 1, -2, NAN, NAN, 0, 0},
      {SETAE_PUNCH_CONE, NAN, NAN, 0, NAN, 0, 0},
      {SETAE_PUNCH_CONE, NAN, NAN, 1.5707963267948966, NAN, 0, 0},
      {SETAE_PUNCH_CONE, NAN, NAN, -0.5, NAN, 0, 0},
      {SETAE_PUNCH_POWER, 1, NAN, NAN, 0, 0, 0},
      {SETAE_PUNCH_POWER, 1, NAN, NAN, INFINITY, 0, 0},
      {SETAE_PUNCH_POWER, NAN, NAN, NAN, 3, 0, 0},
      {(setae_punch_shape)9, 1, 1, 1, 1, 0, 0},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    if (setae_scene_set_punch(s, &bad[i]) != SETAE_ERR_INVALID) {
      fprintf(stderr, "bad punch %zu accepted\n", i);
      check_failures++;
    }
  }
  CHECK(setae_scene_set_punch(s, NULL) == SETAE_ERR_INVALID);
  CHECK(setae_scene_punch(s, &p) == SETAE_OK && p.shape == SETAE_PUNCH_SPHERE && p.R == 7);

  /* unused fields are ignored on input and NaN on output; R only for sphere and power */
  const setae_punch cone = {SETAE_PUNCH_CONE, 5, 6, 0.5, 2, -3, 4};
  CHECK(setae_scene_set_punch(s, &cone) == SETAE_OK);
  CHECK(setae_scene_punch(s, &p) == SETAE_OK);
  CHECK(p.shape == SETAE_PUNCH_CONE && p.half_angle == 0.5 && p.x0 == -3 && p.y0 == 4 &&
        isnan(p.R) && isnan(p.radius_p) && isnan(p.n));
  CHECK(isnan(setae_scene_R(s)));
  const setae_punch power = {SETAE_PUNCH_POWER, 50, 6, 0.5, 4, 0, 0};
  CHECK(setae_scene_set_punch(s, &power) == SETAE_OK);
  CHECK(setae_scene_punch(s, &p) == SETAE_OK && p.n == 4 && p.R == 50 && isnan(p.radius_p));
  CHECK(setae_scene_R(s) == 50);
  setae_scene_free(&s);

  /* the profiles and reaches, by hand: r = 5 from the centre (3, 4) offset */
  const setae_punch sph = {SETAE_PUNCH_SPHERE, 10, NAN, NAN, NAN, 1, 1};
  CHECK_CLOSE(setae_punch_profile(&sph, 4, 5), 25.0 / 20, 1e-15);
  CHECK_CLOSE(setae_punch_reach(&sph, 1.25), 5, 1e-15);
  const setae_punch flat = {SETAE_PUNCH_FLAT, NAN, 5, NAN, NAN, 0, 0};
  CHECK(setae_punch_profile(&flat, 3, 4) == 0);
  CHECK(setae_punch_profile(&flat, 3, 4.001) == INFINITY);
  CHECK(setae_punch_reach(&flat, 0) == 5 && setae_punch_reach(&flat, 10) == 5);
  const setae_punch cn = {SETAE_PUNCH_CONE, NAN, NAN, pi / 3, NAN, 0, 0};
  CHECK_CLOSE(setae_punch_profile(&cn, 3, 4), 5 / sqrt(3.0), 1e-15);
  CHECK_CLOSE(setae_punch_reach(&cn, 5 / sqrt(3.0)), 5, 1e-15);
  const setae_punch pw = {SETAE_PUNCH_POWER, 2, NAN, NAN, 3, 0, 0};
  CHECK_CLOSE(setae_punch_profile(&pw, 3, 4), 125.0 / (3 * 4), 1e-15); /* r^3/(3 R^2) */
  CHECK_CLOSE(setae_punch_reach(&pw, 125.0 / 12), 5, 1e-14);
  const setae_punch pw2 = {SETAE_PUNCH_POWER, 10, NAN, NAN, 2, 1, 1}; /* n = 2: the sphere */
  CHECK_CLOSE(setae_punch_profile(&pw2, 4, 5), setae_punch_profile(&sph, 4, 5), 1e-15);
  CHECK(isnan(setae_punch_profile(NULL, 0, 0)) && isnan(setae_punch_reach(NULL, 1)));
  CHECK(isnan(setae_punch_reach(&sph, -1)) && isnan(setae_punch_reach(&sph, NAN)));
  const setae_punch unknown = {(setae_punch_shape)9, 1, 1, 1, 1, 0, 0};
  CHECK(isnan(setae_punch_profile(&unknown, 0, 0)) && isnan(setae_punch_reach(&unknown, 1)));
}

static void test_pillar_force_laws(void) {
  const double t[] = {0, 1, 2}, v[] = {0, 1, 0};
  setae_discrete_array d = array_ok(); /* E_inf 1, b 1, square spacing 4: A_e = 16 */
  setae_scene *s = scene_with(&d, SETAE_CONTROL_DISPLACEMENT, 3, t, v);
  CHECK(isnan(setae_scene_P_c(s))); /* law none */
  CHECK(setae_scene_set_adhesion_pc(s, 0.01) == SETAE_OK);
  CHECK_CLOSE(setae_scene_P_c(s), 0.16, 1e-15); /* p_c A_e */
  CHECK(setae_scene_p_c(s) == 0.01);
  CHECK(setae_scene_set_adhesion_pc_force(s, 0.3) == SETAE_OK);
  CHECK(setae_scene_adhesion(s) == SETAE_ADHESION_PC && setae_scene_P_c(s) == 0.3);
  CHECK(isnan(setae_scene_p_c(s))); /* given as a force: no pressure */
  CHECK(setae_scene_set_adhesion_schapery_force(s, 0.4) == SETAE_OK);
  CHECK(setae_scene_adhesion(s) == SETAE_ADHESION_SCHAPERY && setae_scene_P_c(s) == 0.4);
  CHECK(setae_scene_set_adhesion_schapery(s, 0.02) == SETAE_OK);
  CHECK_CLOSE(setae_scene_P_c(s), 0.32, 1e-15);
  CHECK(setae_scene_set_adhesion_schapery_kendall(s, 0.5) == SETAE_OK);
  CHECK_CLOSE(setae_scene_P_c(s), sqrt(8 * pi * 1 * 0.5 * 1), 1e-15); /* sqrt(8 pi E G b^3) */
  CHECK_CLOSE(setae_scene_P_c(s), 2 * sqrt(pi), 1e-15);
  CHECK(isnan(setae_scene_p_c(s)));
  CHECK(setae_scene_check(s, NULL, 0) == SETAE_OK);
  /* refused: out of range, a P_c out of range, and Kendall without a discrete array */
  CHECK(setae_scene_set_adhesion_pc_force(s, 0) == SETAE_ERR_INVALID);
  CHECK(setae_scene_set_adhesion_schapery_force(s, NAN) == SETAE_ERR_INVALID);
  CHECK(setae_scene_set_adhesion_schapery_kendall(s, -1) == SETAE_ERR_INVALID);
  d.array.E_inf = 1e60;
  d.array.b = 1e40;
  d.array.l = 1e40;
  d.array.spacing = 1e41;
  CHECK(setae_scene_set_discrete(s, &d) == SETAE_OK);
  CHECK(setae_scene_set_adhesion_schapery_kendall(s, 1e60) == SETAE_ERR_INVALID); /* 1e180 */
  /* the law set before stays, and P_c follows the foundation: b^3 is now 1e120 */
  CHECK_CLOSE(setae_scene_P_c(s), sqrt(8 * pi * 0.5) * 1e90, 1e-14);
  char msg[256];
  setae_scene_fault f;
  CHECK(setae_scene_check_fault(s, &f, NULL, msg, sizeof msg) == SETAE_ERR_INVALID);
  CHECK(f == SETAE_SCENE_FAULT_LAW_CONSTANT && strstr(msg, "critical pillar force P_c") != NULL);
  d = array_ok();
  CHECK(setae_scene_set_discrete(s, &d) == SETAE_OK);
  CHECK(setae_scene_check(s, NULL, 0) == SETAE_OK);
  /* a homogenized foundation: P_c is NaN, and the check refuses a force form */
  CHECK(setae_scene_set_winkler(s, 2) == SETAE_OK);
  CHECK(isnan(setae_scene_P_c(s)));
  CHECK(setae_scene_check_fault(s, &f, NULL, msg, sizeof msg) == SETAE_ERR_INVALID);
  CHECK(f == SETAE_SCENE_FAULT_LAW_CONSTANT && strstr(msg, "needs the discrete foundation"));
  CHECK(setae_scene_set_adhesion_schapery_kendall(s, 0.5) == SETAE_ERR_STATE);
  CHECK(setae_scene_set_adhesion_pc_force(s, 0.5) == SETAE_OK);
  CHECK(setae_scene_check(s, NULL, 0) == SETAE_ERR_INVALID);
  CHECK(setae_scene_set_adhesion_pc(s, 0.5) == SETAE_OK); /* the pressure form is unchanged */
  CHECK(setae_scene_p_c(s) == 0.5 && isnan(setae_scene_P_c(s)));
  CHECK(setae_scene_check(s, NULL, 0) == SETAE_OK);
  /* the homogenized Gc, b, chi form is refused on a discrete array */
  setae_fibril_array fa = array_ok().array;
  CHECK(setae_scene_set_fibrillar(s, &fa) == SETAE_OK);
  CHECK(setae_scene_set_adhesion_schapery_gc(s, 0.1, 1, 2) == SETAE_OK);
  CHECK(setae_scene_set_discrete(s, &d) == SETAE_OK);
  CHECK(setae_scene_check_fault(s, &f, NULL, NULL, 0) == SETAE_ERR_INVALID);
  CHECK(f == SETAE_SCENE_FAULT_LAW_CONSTANT);
  setae_scene_free(&s);
}

/* The check on a discrete scene: tables may reload, force tables unload under any law; the
 * homogenized scene keeps its restrictions, and a punch that is not a sphere at the origin. */
static void test_check(void) {
  const setae_discrete_array d = array_ok();
  const double t[] = {0, 1, 2, 3, 4}, reload[] = {0, 1, 0.2, 1.5, -2};
  setae_scene *s = scene_with(&d, SETAE_CONTROL_DISPLACEMENT, 5, t, reload);
  setae_scene_fault f;
  CHECK(setae_scene_check(s, NULL, 0) == SETAE_OK);
  const setae_punch flat = {SETAE_PUNCH_FLAT, NAN, 20, NAN, NAN, 3, -2};
  CHECK(setae_scene_set_punch(s, &flat) == SETAE_OK);
  CHECK(setae_scene_set_adhesion_schapery_kendall(s, 0.1) == SETAE_OK);
  CHECK(setae_scene_check(s, NULL, 0) == SETAE_OK);
  /* the homogenized engine refuses the scene */
  setae_solver *sv = NULL;
  CHECK(setae_solver_create(s, &sv) == SETAE_ERR_UNSUPPORTED && sv == NULL);
  /* a force table that unloads, reloads and unloads, with an adhesive law */
  const double q[] = {0, 2, 0.5, 3, -1};
  setae_protocol *p = NULL;
  CHECK(setae_protocol_create_table(SETAE_CONTROL_FORCE, 5, t, q, &p) == SETAE_OK);
  CHECK(setae_scene_set_protocol(s, p) == SETAE_OK);
  CHECK(setae_scene_check(s, NULL, 0) == SETAE_OK);
  setae_protocol_free(&p);
  /* a force table starting below 0, a displacement table starting below the surface */
  const double qneg[] = {-1, 2, 0.5, 3, -1};
  CHECK(setae_protocol_create_table(SETAE_CONTROL_FORCE, 5, t, qneg, &p) == SETAE_OK);
  CHECK(setae_scene_set_protocol(s, p) == SETAE_OK);
  CHECK(setae_scene_check_fault(s, &f, NULL, NULL, 0) == SETAE_ERR_INVALID);
  CHECK(f == SETAE_SCENE_FAULT_KNOT);
  setae_protocol_free(&p);
  CHECK(setae_protocol_create_table(SETAE_CONTROL_DISPLACEMENT, 5, t, qneg, &p) == SETAE_OK);
  CHECK(setae_scene_set_protocol(s, p) == SETAE_OK);
  CHECK(setae_scene_check_fault(s, &f, NULL, NULL, 0) == SETAE_ERR_INVALID);
  CHECK(f == SETAE_SCENE_FAULT_KNOT);
  setae_protocol_free(&p);
  /* step-hold-retract needs no t_stop */
  CHECK(setae_protocol_create_step_hold_retract(SETAE_CONTROL_FORCE, 1, 2, 0.1, &p) == SETAE_OK);
  CHECK(setae_scene_set_protocol(s, p) == SETAE_OK);
  CHECK(setae_scene_check(s, NULL, 0) == SETAE_OK);
  setae_protocol_free(&p);

  /* the same parts on a Winkler foundation: the punch first, then the protocol */
  char msg[256];
  CHECK(setae_scene_set_winkler(s, 1) == SETAE_OK);
  CHECK(setae_scene_check_fault(s, &f, NULL, msg, sizeof msg) == SETAE_ERR_UNSUPPORTED);
  CHECK(f == SETAE_SCENE_FAULT_PUNCH_SHAPE);
  CHECK(strcmp(msg, "the homogenized model needs a sphere at the origin; use [foundation] "
                    "type = discrete") == 0);
  const setae_punch off = {SETAE_PUNCH_SPHERE, 10, NAN, NAN, NAN, 0, 1e-3};
  CHECK(setae_scene_set_punch(s, &off) == SETAE_OK);
  CHECK(setae_scene_check_fault(s, &f, NULL, NULL, 0) == SETAE_ERR_UNSUPPORTED);
  CHECK(f == SETAE_SCENE_FAULT_PUNCH_SHAPE);
  const setae_punch pw = {SETAE_PUNCH_POWER, 10, NAN, NAN, 2, 0, 0}; /* n = 2, still not */
  CHECK(setae_scene_set_punch(s, &pw) == SETAE_OK);
  CHECK(setae_scene_check(s, NULL, 0) == SETAE_ERR_UNSUPPORTED);
  CHECK(setae_scene_set_sphere(s, 10) == SETAE_OK);
  CHECK(setae_scene_set_adhesion_none(s) == SETAE_OK);
  CHECK(setae_scene_check(s, NULL, 0) == SETAE_OK);
  CHECK(setae_protocol_create_table(SETAE_CONTROL_DISPLACEMENT, 5, t, reload, &p) == SETAE_OK);
  CHECK(setae_scene_set_protocol(s, p) == SETAE_OK);
  CHECK(setae_scene_check_fault(s, &f, NULL, NULL, 0) == SETAE_ERR_UNSUPPORTED);
  CHECK(f == SETAE_SCENE_FAULT_KNOT);
  setae_protocol_free(&p);
  setae_scene_free(&s);
}

/* ---- good files ------------------------------------------------------------------------------- */

static void test_file_halfspace(void) {
  setae_scene *s = load_input("scene_discrete_halfspace.ini");
  if (!s) return;
  setae_discrete_array d;
  setae_punch p;
  CHECK(setae_scene_foundation(s) == SETAE_FOUNDATION_DISCRETE);
  CHECK(setae_scene_discrete(s, &d) == SETAE_OK);
  CHECK(d.array.E_inf == 2 && d.array.nu == 0.5 && d.array.b == 1 && d.array.l == 4 &&
        d.array.spacing == 3 && d.array.lattice == SETAE_LATTICE_HEXAGONAL &&
        d.array.lambda_s == 1.5);
  CHECK(d.backing.type == SETAE_BACKING_HALFSPACE && isnan(d.backing.H) && d.radius == 30);
  CHECK(setae_scene_punch(s, &p) == SETAE_OK);
  CHECK(p.shape == SETAE_PUNCH_SPHERE && p.R == 100 && p.x0 == 0 && p.y0 == 0);
  CHECK(setae_scene_adhesion(s) == SETAE_ADHESION_SCHAPERY);
  CHECK_CLOSE(setae_scene_P_c(s), sqrt(8 * pi * 2 * 0.01 * 1), 1e-15); /* Kendall, b = 1 */
  CHECK(isnan(setae_scene_p_c(s)));
  const double lf = pi * (1 - 0.25) / 4, c0 = 1 / lf + 1 / 1.5, ae = sqrt(3.0) / 2 * 9;
  CHECK_CLOSE(setae_scene_k_inf(s), 2 / (c0 * ae), 1e-14);
  CHECK(setae_protocol_is_step_hold_retract(setae_scene_protocol(s)));
  CHECK(setae_scene_output_n(s) == 101);
  setae_scene_free(&s);
}

static void test_file_layer(void) {
  setae_scene *s = load_input("scene_discrete_layer.ini");
  if (!s) return;
  setae_discrete_array d;
  setae_punch p;
  CHECK(setae_scene_discrete(s, &d) == SETAE_OK);
  CHECK(d.array.E_inf == 1 && d.array.nu == 0.3 && d.array.b == 0.5 && d.array.l == 2 &&
        d.array.spacing == 2 && d.array.lattice == SETAE_LATTICE_SQUARE &&
        isnan(d.array.lambda_s));
  CHECK(d.backing.type == SETAE_BACKING_LAYER && d.backing.H == 10 && d.backing.nu == 0.3);
  CHECK(d.radius == 25);
  CHECK(setae_scene_punch(s, &p) == SETAE_OK);
  CHECK(p.shape == SETAE_PUNCH_FLAT && p.radius_p == 12 && p.x0 == 1.5 && p.y0 == -0.5 &&
        isnan(p.R));
  CHECK(setae_scene_adhesion(s) == SETAE_ADHESION_PC);
  CHECK(setae_scene_p_c(s) == 0.02);
  CHECK_CLOSE(setae_scene_P_c(s), 0.02 * 4, 1e-15); /* p_c A_e, A_e = 2^2 */
  const setae_protocol *pr = setae_scene_protocol(s);
  CHECK(setae_protocol_control(pr) == SETAE_CONTROL_FORCE && setae_protocol_nknots(pr) == 5);
  if (setae_protocol_nknots(pr) == 5) {
    const double t[] = {0, 5, 10, 15, 20}, q[] = {0, 2, -0.5, 3, 0};
    for (size_t i = 0; i < 5; i++) {
      CHECK(setae_protocol_knot_times(pr)[i] == t[i]);
      CHECK(setae_protocol_knot_values(pr)[i] == q[i]);
    }
  }
  CHECK(setae_material_nterms(setae_scene_material(s)) == 2);
  setae_scene_free(&s);
}

static void test_file_none(void) {
  setae_scene *s = load_input("scene_discrete_none.ini");
  if (!s) return;
  setae_discrete_array d;
  setae_punch p;
  CHECK(setae_scene_discrete(s, &d) == SETAE_OK);
  CHECK(d.backing.type == SETAE_BACKING_NONE && isnan(d.backing.H) && isnan(d.radius));
  CHECK(d.array.nu == 0 && d.array.spacing == 2.5);
  CHECK(setae_scene_punch(s, &p) == SETAE_OK);
  CHECK(p.shape == SETAE_PUNCH_CONE && p.half_angle == 1.2 && p.x0 == 0 && isnan(p.R));
  CHECK(setae_scene_adhesion(s) == SETAE_ADHESION_PC && setae_scene_P_c(s) == 0.3);
  CHECK(isnan(setae_scene_p_c(s)));
  CHECK(setae_protocol_nknots(setae_scene_protocol(s)) == 5);
  CHECK(setae_protocol_knot_values(setae_scene_protocol(s))[0] == 0.2);
  CHECK(setae_scene_t_stop(s) == 35);
  setae_scene_free(&s);
}

static void test_file_power(void) {
  setae_scene *s = load_input("scene_discrete_power.ini");
  if (!s) return;
  setae_punch p;
  CHECK(setae_scene_punch(s, &p) == SETAE_OK);
  CHECK(p.shape == SETAE_PUNCH_POWER && p.n == 4 && p.R == 50 && isnan(p.radius_p));
  CHECK(setae_scene_R(s) == 50);
  CHECK(setae_scene_adhesion(s) == SETAE_ADHESION_SCHAPERY && setae_scene_P_c(s) == 0.25);
  CHECK(setae_protocol_control(setae_scene_protocol(s)) == SETAE_CONTROL_FORCE);
  setae_scene_free(&s);
}

/* ---- the base file and its variants ----------------------------------------------------------- */

static const char *const base_lines[] = {
    /*  1 */ "# discrete base scene",
    /*  2 */ "[material]",
    /*  3 */ "model = standard-solid",
    /*  4 */ "rho = 0.5",
    /*  5 */ "tau = 1",
    /*  6 */ "[foundation]",
    /*  7 */ "type = discrete",
    /*  8 */ "E_inf = 1",
    /*  9 */ "nu = 0.5",
    /* 10 */ "b = 1",
    /* 11 */ "l = 4",
    /* 12 */ "spacing = 4",
    /* 13 */ "lattice = square",
    /* 14 */ "backing = halfspace",
    /* 15 */ "radius = 40",
    /* 16 */ "[punch]",
    /* 17 */ "shape = sphere",
    /* 18 */ "R = 200",
    /* 19 */ "[protocol]",
    /* 20 */ "type = table",
    /* 21 */ "points = 0:0, 1:1, 2:0.5, 3:1.5, 4:-1",
    /* 22 */ "[adhesion]",
    /* 23 */ "law = schapery",
    /* 24 */ "P_c = 0.5",
    /* 25 */ "[output]",
    /* 26 */ "n = 21",
};
#define BASE_N ((int)(sizeof base_lines / sizeof base_lines[0]))

/* The base scene with lines from..to (1-based, inclusive) replaced by repl (NULL: deleted). */
static char *patched(int from, int to, const char *repl) {
  size_t len = repl ? strlen(repl) + 2 : 1;
  for (int i = 0; i < BASE_N; i++) len += strlen(base_lines[i]) + 1;
  char *s = malloc(len);
  if (!s) return NULL;
  s[0] = '\0';
  for (int i = 1; i <= BASE_N + 1; i++) {
    if (i == from && repl) {
      strcat(s, repl);
      strcat(s, "\n");
    }
    if (i <= BASE_N && (i < from || i > to)) {
      strcat(s, base_lines[i - 1]);
      strcat(s, "\n");
    }
  }
  return s;
}

/* Loads the patched base (through the memory loader, named "d.ini"); status, scene, message. */
static int load_patched(int from, int to, const char *repl, setae_scene **s, char *err,
                        size_t errlen) {
  char *text = patched(from, to, repl);
  if (!text) return -100;
  int rc = setae_scene_load_mem("d.ini", text, strlen(text), s, err, errlen);
  free(text);
  return rc;
}

typedef struct {
  int from, to;
  const char *repl;
  int status;
  const char *want; /* the message's start, from the line on: "LINE: [section] key: ..." */
} bad_case;

/* A bad case whose [adhesion] and [output] sections are replaced too (by rest). */
typedef struct {
  bad_case c;
  const char *rest;
} rest_case;

/* The [adhesion] and [output] sections with law = none. */
#define LAW_NONE "[adhesion]\nlaw = none\n[output]\nn = 21\n"

/* A Winkler [foundation] body replacing base lines 7-15 (2 lines: later lines move up by 7). */
#define WINKLER "type = winkler\nk_inf = 2"
/* A fibrillar [foundation] body replacing base lines 7-15 (same lines, no backing or radius). */
#define FIBR "type = fibrillar\nE_inf = 1\nnu = 0.5\nb = 1\nl = 4\nspacing = 4\nlattice = square"

static const bad_case bad_cases[] = {
    /* [foundation] type = discrete: ranges */
    {15, 15, "radius = 0", SETAE_ERR_INVALID,
     "15: [foundation] radius: expected a number in [1e-60, 1e60], got '0'"},
    {15, 15, "radius = -5", SETAE_ERR_INVALID,
     "15: [foundation] radius: expected a number in [1e-60, 1e60], got '-5'"},
    {15, 15, "radius = inf", SETAE_ERR_PARSE,
     "15: [foundation] radius: expected a finite number in [1e-60, 1e60], got 'inf'"},
    {12, 12, "spacing = 2", SETAE_ERR_INVALID,
     "12: [foundation] spacing: expected a number > 2b = 2 (pillars of radius b = 1 must not "
     "overlap), got '2'"},
    {12, 12, "spacing = 1.5", SETAE_ERR_INVALID, "12: [foundation] spacing: expected a number > 2b"},
    {14, 14, "backing = layer\nH = 0", SETAE_ERR_INVALID,
     "15: [foundation] H: expected a number in [1e-60, 1e60], got '0'"},
    {14, 14, "backing = layer\nH = -1", SETAE_ERR_INVALID,
     "15: [foundation] H: expected a number in [1e-60, 1e60], got '-1'"},
    {14, 14, "backing = rigid", SETAE_ERR_PARSE,
     "14: [foundation] backing: expected 'none', 'halfspace' or 'layer', got 'rigid'"},
    {13, 13, "lattice = triangular", SETAE_ERR_PARSE,
     "13: [foundation] lattice: expected 'square' or 'hexagonal', got 'triangular'"},
    {9, 9, "nu = 0.6", SETAE_ERR_INVALID, "9: [foundation] nu: expected a number in [0, 0.5]"},
    {13, 13, "lattice = square\nlambda_s = 0", SETAE_ERR_INVALID,
     "14: [foundation] lambda_s: expected a number in [1e-60, 1e60], got '0'"},
    /* missing and misplaced keys */
    {14, 14, NULL, SETAE_ERR_PARSE,
     "6: [foundation] backing: missing required key for type = discrete"},
    {14, 14, "backing = layer", SETAE_ERR_PARSE,
     "6: [foundation] H: missing required key for backing = layer"},
    {8, 8, NULL, SETAE_ERR_PARSE, "6: [foundation] E_inf: missing required key for type = discrete"},
    {12, 12, NULL, SETAE_ERR_PARSE,
     "6: [foundation] spacing: missing required key for type = discrete"},
    {13, 13, NULL, SETAE_ERR_PARSE,
     "6: [foundation] lattice: missing required key for type = discrete"},
    {15, 15, "H = 10", SETAE_ERR_PARSE, "15: [foundation] H: key not used by backing = halfspace"},
    {14, 15, "backing = none\nH = 10", SETAE_ERR_PARSE,
     "15: [foundation] H: key not used by backing = none"},
    {15, 15, "k_inf = 2", SETAE_ERR_PARSE, "15: [foundation] k_inf: key not used by type = discrete"},
    {15, 15, "c0bar = 3", SETAE_ERR_PARSE, "15: [foundation] c0bar: key not used by type = discrete"},
    {7, 15, FIBR "\nbacking = halfspace", SETAE_ERR_PARSE,
     "14: [foundation] backing: key not used by type = fibrillar"},
    {7, 15, FIBR "\nradius = 40", SETAE_ERR_PARSE,
     "14: [foundation] radius: key not used by type = fibrillar"},
    {7, 15, FIBR "\nH = 4", SETAE_ERR_PARSE, "14: [foundation] H: key not used by type = fibrillar"},
    {7, 15, WINKLER "\nbacking = none", SETAE_ERR_PARSE,
     "9: [foundation] backing: key not used by type = winkler"},
    {7, 15, WINKLER "\nradius = 40", SETAE_ERR_PARSE,
     "9: [foundation] radius: key not used by type = winkler"},
    {7, 15, WINKLER "\nH = 1", SETAE_ERR_PARSE, "9: [foundation] H: key not used by type = winkler"},
    {15, 15, "Radius = 40", SETAE_ERR_PARSE,
     "15: [foundation] Radius: unknown key, expected type, k_inf, E_inf, nu, b, l, spacing, "
     "lattice, lambda_s, c0bar, backing, H, radius, patch, nx, ny or sites"},
    /* [punch]: shapes, ranges, keys of another shape */
    {17, 17, "shape = ellipsoid", SETAE_ERR_PARSE,
     "17: [punch] shape: expected 'sphere', 'flat', 'cone' or 'power', got 'ellipsoid'"},
    {17, 18, "shape = flat\nradius_p = 0", SETAE_ERR_INVALID,
     "18: [punch] radius_p: expected a number in [1e-60, 1e60], got '0'"},
    {17, 18, "shape = cone\nhalf_angle = 0", SETAE_ERR_INVALID,
     "18: [punch] half_angle: expected a number strictly between 0 and pi/2 (radians), got '0'"},
    {17, 18, "shape = cone\nhalf_angle = 1.5707963267948966", SETAE_ERR_INVALID,
     "18: [punch] half_angle: expected a number strictly between 0 and pi/2 (radians), got "
     "'1.5707963267948966'"},
    {17, 18, "shape = cone\nhalf_angle = 2", SETAE_ERR_INVALID,
     "18: [punch] half_angle: expected a number strictly between 0 and pi/2"},
    {17, 18, "shape = cone\nhalf_angle = -0.3", SETAE_ERR_INVALID,
     "18: [punch] half_angle: expected a number strictly between 0 and pi/2"},
    {17, 18, "shape = cone\nhalf_angle = 60deg", SETAE_ERR_PARSE,
     "18: [punch] half_angle: expected a number strictly between 0 and pi/2 (radians), got "
     "'60deg'"},
    {17, 18, "shape = power\nn = 0\nR = 10", SETAE_ERR_INVALID,
     "18: [punch] n: expected a number > 0, got '0'"},
    {17, 18, "shape = power\nn = -2\nR = 10", SETAE_ERR_INVALID,
     "18: [punch] n: expected a number > 0, got '-2'"},
    {17, 18, "shape = power\nn = 3\nR = 0", SETAE_ERR_INVALID,
     "19: [punch] R: expected a number in [1e-60, 1e60], got '0'"},
    {17, 18, "shape = sphere\nR = 200\nx0 = 1e-70", SETAE_ERR_INVALID,
     "19: [punch] x0: expected a number: 0 or of magnitude in [1e-60, 1e60], got '1e-70'"},
    {17, 18, "shape = sphere\nR = 200\ny0 = nan", SETAE_ERR_PARSE,
     "19: [punch] y0: expected a finite number: 0 or of magnitude in [1e-60, 1e60], got 'nan'"},
    {17, 18, "shape = flat", SETAE_ERR_PARSE,
     "16: [punch] radius_p: missing required key for shape = flat"},
    {17, 18, "shape = cone", SETAE_ERR_PARSE,
     "16: [punch] half_angle: missing required key for shape = cone"},
    {17, 18, "shape = power\nR = 10", SETAE_ERR_PARSE,
     "16: [punch] n: missing required key for shape = power"},
    {17, 18, "shape = power\nn = 3", SETAE_ERR_PARSE,
     "16: [punch] R: missing required key for shape = power"},
    {18, 18, NULL, SETAE_ERR_PARSE, "16: [punch] R: missing required key for shape = sphere"},
    {17, 17, "shape = flat", SETAE_ERR_PARSE, "18: [punch] R: key not used by shape = flat"},
    {17, 17, "shape = cone\nhalf_angle = 0.5", SETAE_ERR_PARSE,
     "19: [punch] R: key not used by shape = cone"},
    {18, 18, "R = 200\nradius_p = 3", SETAE_ERR_PARSE,
     "19: [punch] radius_p: key not used by shape = sphere"},
    {18, 18, "R = 200\nn = 2", SETAE_ERR_PARSE, "19: [punch] n: key not used by shape = sphere"},
    {17, 18, "shape = power\nn = 3\nR = 10\nhalf_angle = 1", SETAE_ERR_PARSE,
     "20: [punch] half_angle: key not used by shape = power"},
    {18, 18, "R = 200\nz0 = 1", SETAE_ERR_PARSE,
     "19: [punch] z0: unknown key, expected shape, R, radius_p, half_angle, n, x0, y0, tilt_x or tilt_y"},
    /* [adhesion] on a discrete foundation: exactly one of p_c, P_c (and Gc for schapery) */
    {24, 24, "P_c = 0.5\np_c = 0.01", SETAE_ERR_PARSE,
     "25: [adhesion] p_c: key not used when P_c is given (line 24)"},
    {24, 24, "p_c = 0.01\nP_c = 0.5", SETAE_ERR_PARSE,
     "25: [adhesion] P_c: key not used when p_c is given (line 24)"},
    {24, 24, "Gc = 0.1\nP_c = 0.5", SETAE_ERR_PARSE,
     "25: [adhesion] P_c: key not used when Gc is given (line 24)"},
    {24, 24, "p_c = 0.01\nchi = 0.5\nGc = 0.1", SETAE_ERR_PARSE,
     "25: [adhesion] chi: key not used by type = discrete (Gc is then Kendall's: the foundation "
     "gives the pillar radius b, and chi is not needed)"},
    {24, 24, "Gc = 0.1\nb = 1", SETAE_ERR_PARSE,
     "25: [adhesion] b: key not used by type = discrete (Gc is then Kendall's: the foundation "
     "gives the pillar radius b"},
    {23, 24, "law = pc\nP_c = 0.5\nGc = 0.1", SETAE_ERR_PARSE,
     "25: [adhesion] Gc: key not used by law = pc"},
    {23, 24, "law = pc\nP_c = 0.5\nchi = 0.1", SETAE_ERR_PARSE,
     "25: [adhesion] chi: key not used by law = pc"},
    {23, 24, "law = pc\nP_c = 0.5\ndl_max = 0.1", SETAE_ERR_PARSE,
     "25: [adhesion] dl_max: key not used by law = pc"},
    {23, 24, "law = none\nP_c = 0.5", SETAE_ERR_PARSE,
     "24: [adhesion] P_c: key not used by law = none"},
    {23, 24, "law = slp\ndl_max = 0.1\nP_c = 0.5", SETAE_ERR_PARSE,
     "25: [adhesion] P_c: key not used by law = slp"},
    {24, 24, NULL, SETAE_ERR_PARSE,
     "22: [adhesion] p_c: missing required key for law = schapery (or P_c, or Gc)"},
    {23, 24, "law = pc", SETAE_ERR_PARSE,
     "22: [adhesion] p_c: missing required key for law = pc (or P_c)"},
    {24, 24, "P_c = 0", SETAE_ERR_INVALID,
     "24: [adhesion] P_c: expected a number in [1e-60, 1e60], got '0'"},
    {24, 24, "P_c = -0.5", SETAE_ERR_INVALID,
     "24: [adhesion] P_c: expected a number in [1e-60, 1e60], got '-0.5'"},
    {24, 24, "Gc = 0", SETAE_ERR_INVALID,
     "24: [adhesion] Gc: expected a number in [1e-60, 1e60], got '0'"},
    {23, 24, "law = pc\np_c = -1", SETAE_ERR_INVALID,
     "24: [adhesion] p_c: expected a number in [1e-60, 1e60], got '-1'"},
    /* P_c on a homogenized foundation: an error naming the key */
    {7, 15, WINKLER, SETAE_ERR_PARSE,
     "17: [adhesion] P_c: expected p_c (a pressure) with type = winkler (the critical pillar "
     "force P_c needs [foundation] type = discrete), got '0.5'"},
    {7, 24, FIBR "\n[punch]\nshape = sphere\nR = 200\n[protocol]\ntype = table\n"
                 "points = 0:0, 1:1, 2:0\n[adhesion]\nlaw = pc\nP_c = 0.5",
     SETAE_ERR_PARSE, "22: [adhesion] P_c: expected p_c (a pressure) with type = fibrillar"},
    /* the homogenized rules stay for winkler and fibrillar */
    {7, 24, WINKLER "\n[punch]\nshape = sphere\nR = 200\n[protocol]\ntype = table\n"
                    "points = 0:0, 1:1, 2:0.5, 3:1.5, 4:-1\n[adhesion]\nlaw = schapery\np_c = 0.1",
     SETAE_ERR_UNSUPPORTED, "14: [protocol] points: the protocol must load"},
};


static const rest_case rest_cases[] = {
    /* the homogenized model needs a sphere at the origin (the check, at the shape or offset) */
    {{7, 18, WINKLER "\n[punch]\nshape = flat\nradius_p = 20", SETAE_ERR_UNSUPPORTED,
     "10: [punch] shape: the homogenized model needs a sphere at the origin; use [foundation] "
     "type = discrete"},
     LAW_NONE},
    {{7, 18, WINKLER "\n[punch]\nshape = sphere\nR = 200\nx0 = 0\ny0 = 2", SETAE_ERR_UNSUPPORTED,
     "13: [punch] y0: the homogenized model needs a sphere at the origin"}, LAW_NONE},
    {{7, 18, FIBR "\n[punch]\nshape = sphere\nR = 200\nx0 = -1", SETAE_ERR_UNSUPPORTED,
     "17: [punch] x0: the homogenized model needs a sphere at the origin"}, LAW_NONE},
    /* numbers in range whose P_c is not: Kendall's reported at Gc, p_c A_e at p_c */
    {{8, 12, "E_inf = 1e60\nnu = 0.5\nb = 1e40\nl = 1e40\nspacing = 1e41", SETAE_ERR_INVALID,
     "24: [adhesion] Gc: expected a value that gives a critical pillar force P_c = sqrt(8 pi "
     "E_inf Gc b^3) in [1e-60, 1e60] (b and E_inf of [foundation]), got Gc = 1e60"},
     "[adhesion]\nlaw = schapery\nGc = 1e60\n[output]\nn = 21\n"},
    {{12, 12, "spacing = 10", SETAE_ERR_INVALID,
     "24: [adhesion] p_c: the critical pillar force P_c (p_c A_e, or Kendall's sqrt(8 pi E_inf "
     "G_c b^3)) must lie in [1e-60, 1e60]"},
     "[adhesion]\nlaw = pc\np_c = 1e60\n[output]\nn = 21\n"},
};

/* Loads the patched base (with everything from [adhesion] on replaced by extra, unless NULL) and
 * checks the status, that no scene is left, and the message's start. */
static void run_bad(const bad_case *c, const char *extra, int index) {
  char err[600], want[700];
  setae_scene *s = NULL;
  int rc;
  if (extra) { /* replace the adhesion lines too */
    char *text = patched(c->from, c->to, c->repl), *full = NULL;
    if (!text) return;
    char *adh = strstr(text, "[adhesion]");
    size_t head = adh ? (size_t)(adh - text) : strlen(text);
    full = malloc(head + strlen(extra) + 1);
    if (!full) {
      free(text);
      return;
    }
    memcpy(full, text, head);
    strcpy(full + head, extra);
    rc = setae_scene_load_mem("d.ini", full, strlen(full), &s, err, sizeof err);
    free(full);
    free(text);
  } else {
    rc = load_patched(c->from, c->to, c->repl, &s, err, sizeof err);
  }
  snprintf(want, sizeof want, "d.ini:%s", c->want);
  int ok = rc == c->status && s == NULL && strncmp(err, want, strlen(want)) == 0 &&
           strchr(err, '\n') == NULL;
  if (getenv("SETAE_TEST_VERBOSE")) printf("case %2d: %s\n", index, err);
  if (!ok) {
    fprintf(stderr, "case %d: rc = %d (want %d)\n  got  \"%s\"\n  want \"%s...\"\n", index, rc,
            c->status, err, want);
    check_failures++;
  }
  setae_scene_free(&s);
}

static void test_bad_files(void) {
  for (size_t i = 0; i < sizeof bad_cases / sizeof bad_cases[0]; i++)
    run_bad(&bad_cases[i], NULL, (int)i);
  for (size_t i = 0; i < sizeof rest_cases / sizeof rest_cases[0]; i++)
    run_bad(&rest_cases[i].c, rest_cases[i].rest, 100 + (int)i);
}

/* Variants of the base that load: every backing, every shape with an offset, the law forms. */
static void test_good_variants(void) {
  char err[600];
  setae_scene *s = NULL;
  setae_discrete_array d;
  setae_punch p;
  int rc = load_patched(BASE_N + 1, BASE_N, NULL, &s, err, sizeof err);
  if (rc) fprintf(stderr, "base: %s\n", err);
  CHECK(rc == SETAE_OK && s);
  if (s) {
    CHECK(setae_scene_discrete(s, &d) == SETAE_OK && d.radius == 40 &&
          d.backing.type == SETAE_BACKING_HALFSPACE);
    CHECK(setae_scene_P_c(s) == 0.5 && setae_scene_adhesion(s) == SETAE_ADHESION_SCHAPERY);
    CHECK(setae_protocol_nknots(setae_scene_protocol(s)) == 5); /* it reloads */
  }
  setae_scene_free(&s);

  rc = load_patched(14, 15, "backing = layer\nH = 20", &s, err, sizeof err);
  if (rc) fprintf(stderr, "layer: %s\n", err);
  CHECK(rc == SETAE_OK && s);
  if (s && setae_scene_discrete(s, &d) == SETAE_OK)
    CHECK(d.backing.type == SETAE_BACKING_LAYER && d.backing.H == 20 && d.backing.nu == 0.5 &&
          isnan(d.radius));
  setae_scene_free(&s);

  rc = load_patched(14, 14, "backing = none", &s, err, sizeof err);
  CHECK(rc == SETAE_OK && s);
  if (s && setae_scene_discrete(s, &d) == SETAE_OK)
    CHECK(d.backing.type == SETAE_BACKING_NONE && d.radius == 40);
  setae_scene_free(&s);

  static const struct {
    const char *repl;
    setae_punch want;
  } shapes[] = {
      {"shape = sphere\nR = 200\nx0 = 3\ny0 = -4", {SETAE_PUNCH_SPHERE, 200, NAN, NAN, NAN, 3, -4}},
      {"shape = flat\nradius_p = 20\ny0 = 2.5", {SETAE_PUNCH_FLAT, NAN, 20, NAN, NAN, 0, 2.5}},
      {"shape = cone\nx0 = -1\nhalf_angle = 1.4", {SETAE_PUNCH_CONE, NAN, NAN, 1.4, NAN, -1, 0}},
      {"shape = power\nR = 30\nn = 1.5", {SETAE_PUNCH_POWER, 30, NAN, NAN, 1.5, 0, 0}},
  };
  for (size_t i = 0; i < sizeof shapes / sizeof shapes[0]; i++) {
    rc = load_patched(17, 18, shapes[i].repl, &s, err, sizeof err);
    if (rc) fprintf(stderr, "shape %zu: %s\n", i, err);
    CHECK(rc == SETAE_OK && s);
    if (!s || setae_scene_punch(s, &p) != SETAE_OK) {
      setae_scene_free(&s);
      continue;
    }
    const setae_punch *w = &shapes[i].want;
#define SAME(f) ((isnan(p.f) && isnan(w->f)) || p.f == w->f)
    if (!(p.shape == w->shape && SAME(R) && SAME(radius_p) && SAME(half_angle) && SAME(n) &&
          SAME(x0) && SAME(y0))) {
      fprintf(stderr, "shape %zu read back wrong\n", i);
      check_failures++;
    }
#undef SAME
    setae_scene_free(&s);
  }

  /* the law forms: P_c = p_c A_e (A_e = 16), as given, or Kendall's (E_inf = 1, b = 1) */
  static const struct {
    const char *repl;
    setae_adhesion_law law;
    double P_c, p_c;
  } laws[] = {
      {"law = pc\np_c = 0.01", SETAE_ADHESION_PC, 0.16, 0.01},
      {"law = pc\nP_c = 0.7", SETAE_ADHESION_PC, 0.7, NAN},
      {"law = schapery\np_c = 0.02", SETAE_ADHESION_SCHAPERY, 0.32, 0.02},
      {"law = schapery\nGc = 0.5", SETAE_ADHESION_SCHAPERY, 2 * 1.7724538509055160, NAN},
      {"law = slp\ndl_max = 0.1", SETAE_ADHESION_SLP, NAN, NAN},
      {"law = none", SETAE_ADHESION_NONE, NAN, NAN},
  };
  for (size_t i = 0; i < sizeof laws / sizeof laws[0]; i++) {
    rc = load_patched(23, 24, laws[i].repl, &s, err, sizeof err);
    if (rc) fprintf(stderr, "law %zu: %s\n", i, err);
    CHECK(rc == SETAE_OK && s);
    if (!s) continue;
    CHECK(setae_scene_adhesion(s) == laws[i].law);
    if (isnan(laws[i].P_c))
      CHECK(isnan(setae_scene_P_c(s)));
    else
      CHECK_CLOSE(setae_scene_P_c(s), laws[i].P_c, 1e-15);
    CHECK((isnan(laws[i].p_c) && isnan(setae_scene_p_c(s))) || setae_scene_p_c(s) == laws[i].p_c);
    setae_scene_free(&s);
  }

  /* a force table that unloads, reloads and unloads with an adhesive law; step-hold-retract */
  rc = load_patched(20, 21, "type = table\ncontrol = force\npoints = 0:0, 1:2, 2:-0.3, 3:1, 4:0",
                    &s, err, sizeof err);
  if (rc) fprintf(stderr, "force table: %s\n", err);
  CHECK(rc == SETAE_OK && s);
  setae_scene_free(&s);
  rc = load_patched(20, 21, "type = step-hold-retract\ndelta_max = 1\nt_hold = 10\nV = 0.1", &s,
                    err, sizeof err);
  CHECK(rc == SETAE_OK && s);
  setae_scene_free(&s);
}

/* The two shipped discrete scenes (models/) load with the values their files give. */
static void test_models(const char *dir) {
  char path[4096], err[512];
  setae_scene *s = NULL;
  setae_discrete_array d;
  setae_punch p;
  snprintf(path, sizeof path, "%s/discrete_sphere_halfspace.ini", dir);
  int rc = setae_scene_load(path, &s, err, sizeof err);
  if (rc) fprintf(stderr, "%s\n", err);
  CHECK(rc == SETAE_OK && s);
  if (s) {
    CHECK(setae_scene_discrete(s, &d) == SETAE_OK && d.backing.type == SETAE_BACKING_HALFSPACE &&
          d.radius == 40 && d.array.spacing == 4 && d.array.l == 4);
    CHECK(setae_scene_punch(s, &p) == SETAE_OK && p.shape == SETAE_PUNCH_SPHERE && p.R == 200);
    CHECK(setae_scene_adhesion(s) == SETAE_ADHESION_SCHAPERY && setae_scene_P_c(s) == 0.5);
    CHECK(setae_protocol_is_step_hold_retract(setae_scene_protocol(s)));
    CHECK(setae_scene_output_n(s) == 201);
    CHECK_CLOSE(setae_material_rho(setae_scene_material(s)), 0.5, 1e-15);
  }
  setae_scene_free(&s);
  snprintf(path, sizeof path, "%s/discrete_flat_layer.ini", dir);
  rc = setae_scene_load(path, &s, err, sizeof err);
  if (rc) fprintf(stderr, "%s\n", err);
  CHECK(rc == SETAE_OK && s);
  if (s) {
    CHECK(setae_scene_discrete(s, &d) == SETAE_OK && d.backing.type == SETAE_BACKING_LAYER &&
          d.backing.H == 20);
    CHECK(setae_scene_punch(s, &p) == SETAE_OK && p.shape == SETAE_PUNCH_FLAT &&
          p.radius_p == 20);
    CHECK(setae_scene_adhesion(s) == SETAE_ADHESION_PC && setae_scene_P_c(s) == 0.5);
    CHECK(!setae_protocol_is_load_unload(setae_scene_protocol(s))); /* it reloads */
  }
  setae_scene_free(&s);
}

int main(int argc, char **argv) {
  test_discrete_setter();
  test_punch();
  test_pillar_force_laws();
  test_check();
  test_file_halfspace();
  test_file_layer();
  test_file_none();
  test_file_power();
  test_bad_files();
  test_good_variants();
  if (argc > 1) test_models(argv[1]);
  CHECK_DONE();
}
