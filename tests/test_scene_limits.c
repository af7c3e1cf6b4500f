/* test_scene_limits.c: the documented limits of a scene, through the setters and through scene
 * files at the boundary: the output cap SETAE_OUTPUT_N_MAX and the scale range
 * [SETAE_SCALE_MIN, SETAE_SCALE_MAX] of every dimensional input. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "setae/error.h"
#include "setae/io.h"
#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/scene.h"

#ifndef SETAE_OUTPUT_N_MAX /* before it was declared (to build this test on older code) */
#define SETAE_OUTPUT_N_MAX 1000000
#endif

/* A valid scene template: each %s is replaced, in order, by the text of one section body. */
static const char *const section_names[] = {"material", "foundation", "punch", "protocol",
                                            "adhesion", "output"};
static const char *default_body[] = {
    "model = standard-solid\nrho = 0.5\ntau = 1\n",
    "type = winkler\nk_inf = 2\n",
    "shape = sphere\nR = 10\n",
    "type = step-hold-retract\ndelta_max = 0.1\nt_hold = 1\nV = 0.01\n",
    "law = slp\ndl_max = 0.05\n",
    "n = 50\n",
};
#define NSEC 6

/* Makes the default [foundation] fibrillar (E_inf = c0bar = 1), for Schapery's Gc form. */
static void default_body_foundation_fibrillar(int on) {
  default_body[1] = on ? "type = fibrillar\nE_inf = 1\nc0bar = 1\n" : "type = winkler\nk_inf = 2\n";
}

/* Loads the default scene with section sec's body replaced by body (sec < 0: none replaced);
 * the status, and the message in err. The file is "[section]\nbody" for each section in order,
 * so line 2 is the first line of the [material] body, etc. */
static int load_with(int sec, const char *body, char *err, size_t errlen, char *path,
                     size_t pathlen) {
  const char *dir = getenv("TMPDIR");
  if (!dir || !*dir) dir = "/tmp";
  snprintf(path, pathlen, "%s/setae_limits_XXXXXX", dir);
  int fd = mkstemp(path);
  if (fd < 0) return -100;
  FILE *f = fdopen(fd, "w");
  if (!f) {
    close(fd);
    return -100;
  }
  for (int i = 0; i < NSEC; i++)
    fprintf(f, "[%s]\n%s", section_names[i], i == sec ? body : default_body[i]);
  if (fclose(f) != 0) return -100;
  setae_scene *s = NULL;
  int rc = setae_scene_load(path, &s, err, errlen);
  if (rc == SETAE_OK) CHECK(s != NULL);
  else CHECK(s == NULL);
  setae_scene_free(&s);
  unlink(path);
  return rc;
}

/* A file case: section sec's body, the expected status, and (on failure) the expected line
 * (1-based, counted in the whole file) and two substrings of the message. */
typedef struct {
  int sec;
  const char *body;
  int status;
  int line;
  const char *key, *what;
} file_case;

/* Line of the first body line of section sec when earlier sections hold their defaults. */
static int body_line(int sec) {
  int line = 1;
  for (int i = 0; i < sec; i++) {
    line++; /* header */
    for (const char *c = default_body[i]; *c; c++) line += *c == '\n';
  }
  return line + 1;
}

static void run_file_cases(const file_case *cases, size_t n) {
  for (size_t i = 0; i < n; i++) {
    const file_case *c = &cases[i];
    char err[512] = "", path[512], want[600];
    int rc = load_with(c->sec, c->body, err, sizeof err, path, sizeof path);
    int ok = rc == c->status;
    if (ok && c->status != SETAE_OK) {
      snprintf(want, sizeof want, "%s:%d: ", path, body_line(c->sec) + c->line - 1);
      ok = strstr(err, want) == err && strstr(err, c->key) && strstr(err, c->what) &&
           !strchr(err, '\n');
    }
    if (getenv("SETAE_TEST_VERBOSE")) printf("[%s] %s -> %s\n", section_names[c->sec], c->body, err);
    if (!ok) {
      fprintf(stderr, "file case %zu ([%s] \"%s\"): rc = %d (want %d), err = \"%s\"\n", i,
              section_names[c->sec], c->body, rc, c->status, err);
      check_failures++;
    }
  }
}

/* ---- the output cap ----------------------------------------------------------------------- */

static const file_case n_cases[] = {
    {5, "n = 1000000\n", SETAE_OK, 0, NULL, NULL},
    {5, "n = 1000001\n", SETAE_ERR_INVALID, 1, "[output] n", "<= 1000000"},
    {5, "n = 1e8\n", SETAE_ERR_INVALID, 1, "[output] n", "expected an integer >= 2 and <= 1000000"},
    {5, "n = 9007199254740992\n", SETAE_ERR_INVALID, 1, "[output] n", "<= 1000000"},
    {5, "n = 1\n", SETAE_ERR_INVALID, 1, "[output] n", "integer >= 2"},
};

static void test_output_cap(void) {
  setae_scene *s = NULL;
  CHECK(setae_scene_create(&s) == SETAE_OK);
  CHECK(setae_scene_set_output(s, SETAE_OUTPUT_N_MAX, NAN) == SETAE_OK);
  CHECK(setae_scene_output_n(s) == SETAE_OUTPUT_N_MAX);
  CHECK(setae_scene_set_output(s, (size_t)SETAE_OUTPUT_N_MAX + 1, NAN) == SETAE_ERR_INVALID);
  CHECK(setae_scene_set_output(s, 100000000, NAN) == SETAE_ERR_INVALID);
  CHECK(setae_scene_output_n(s) == SETAE_OUTPUT_N_MAX); /* a refused value changes nothing */
  setae_scene_free(&s);
  run_file_cases(n_cases, sizeof n_cases / sizeof n_cases[0]);
}

/* ---- the scale range through the setters --------------------------------------------------- */

#define MIN SETAE_SCALE_MIN
#define MAX SETAE_SCALE_MAX

/* The boundary values of a dimensional input that must be > 0: MIN and MAX are accepted; MIN/10,
 * MAX*10, 0, a negative value, NaN and infinity are not. zero_ok: 0 is accepted too. */
static const double accepted[] = {MIN, MAX, 1.0};
static const double refused[] = {MIN / 10, MAX * 10, -MIN, -1.0, NAN, INFINITY, 1e-300, 1e300};

typedef int (*scalar_setter)(setae_scene *s, double v);
static int set_winkler(setae_scene *s, double v) { return setae_scene_set_winkler(s, v); }
static int set_sphere(setae_scene *s, double v) { return setae_scene_set_sphere(s, v); }
static int set_slp(setae_scene *s, double v) { return setae_scene_set_adhesion_slp(s, v); }
static int set_pc(setae_scene *s, double v) { return setae_scene_set_adhesion_pc(s, v); }
static int set_schapery(setae_scene *s, double v) { return setae_scene_set_adhesion_schapery(s, v); }
static int set_t_stop(setae_scene *s, double v) { return setae_scene_set_output(s, 10, v); }
static int set_c0bar(setae_scene *s, double v) { return setae_scene_set_fibrillar_c0bar(s, 1, v); }
static int set_E_c0bar(setae_scene *s, double v) { return setae_scene_set_fibrillar_c0bar(s, v, 1); }
/* the fibrillar geometry with one field replaced (b and spacing scale together) */
static int set_geometry(setae_scene *s, double v, int field) {
  setae_fibril_array f = {1.0, 0.3, 0.5, 4.0, 2.0, SETAE_LATTICE_SQUARE, NAN};
  switch (field) {
  case 0: f.E_inf = v; break;
  case 1: f.b = v; f.spacing = 4 * v; f.l = v; break;
  case 2: f.l = v; f.b = v; f.spacing = 4 * v; break;
  case 3: f.spacing = v; f.b = v / 4; f.l = v / 4; break;
  default: f.lambda_s = v; break;
  }
  return setae_scene_set_fibrillar(s, &f);
}
static int set_geo_E(setae_scene *s, double v) { return set_geometry(s, v, 0); }
static int set_geo_b(setae_scene *s, double v) { return set_geometry(s, v, 1); }
static int set_geo_lambda_s(setae_scene *s, double v) { return set_geometry(s, v, 4); }
/* Schapery's Gc form: Gc, b and chi together at v keep p_c = sqrt(v) in range */
static int set_gc(setae_scene *s, double v) {
  setae_scene_set_fibrillar_c0bar(s, 1, 1);
  return setae_scene_set_adhesion_schapery_gc(s, v, 1, 1);
}
static int set_gc_b(setae_scene *s, double v) {
  setae_scene_set_fibrillar_c0bar(s, 1, 1);
  return setae_scene_set_adhesion_schapery_gc(s, 1, v, v);
}
static int set_gc_chi(setae_scene *s, double v) {
  setae_scene_set_fibrillar_c0bar(s, 1, 1);
  return setae_scene_set_adhesion_schapery_gc(s, v, 1, v);
}

/* flags of check_setter */
#define ZERO_OK 1 /* 0 is accepted */
#define NAN_OK 2  /* NaN is accepted (it means "not given") */
#define DERIVED 4 /* MIN and MAX themselves may be refused: a derived scale (k_inf) is not in range */

static void check_setter(const char *name, scalar_setter f, int flags) {
  const int zero_ok = (flags & ZERO_OK) != 0;
  setae_scene *s = NULL;
  if (setae_scene_create(&s) != SETAE_OK) {
    check_failures++;
    return;
  }
  for (size_t i = 0; i < sizeof accepted / sizeof accepted[0]; i++)
    if ((!(flags & DERIVED) || accepted[i] == 1.0) && f(s, accepted[i]) != SETAE_OK) {
      fprintf(stderr, "%s(%g): refused\n", name, accepted[i]);
      check_failures++;
    }
  for (size_t i = 0; i < sizeof refused / sizeof refused[0]; i++)
    if (!(isnan(refused[i]) && (flags & NAN_OK)) && f(s, refused[i]) != SETAE_ERR_INVALID) {
      fprintf(stderr, "%s(%g): accepted\n", name, refused[i]);
      check_failures++;
    }
  if ((f(s, 0.0) == SETAE_OK) != zero_ok) {
    fprintf(stderr, "%s(0): %s\n", name, zero_ok ? "refused" : "accepted");
    check_failures++;
  }
  setae_scene_free(&s);
}

static void test_scene_setters(void) {
  check_setter("set_winkler", set_winkler, 0);
  check_setter("set_sphere", set_sphere, 0);
  check_setter("set_adhesion_slp", set_slp, ZERO_OK);
  check_setter("set_adhesion_pc", set_pc, 0);
  check_setter("set_adhesion_schapery", set_schapery, 0);
  check_setter("set_output t_stop", set_t_stop, NAN_OK);
  check_setter("set_fibrillar_c0bar c0bar", set_c0bar, 0);
  check_setter("set_fibrillar_c0bar E_inf", set_E_c0bar, 0);
  check_setter("set_fibrillar E_inf", set_geo_E, DERIVED);
  check_setter("set_fibrillar b, l, spacing", set_geo_b, DERIVED);
  check_setter("set_fibrillar lambda_s", set_geo_lambda_s, DERIVED | NAN_OK);
  check_setter("set_adhesion_schapery_gc Gc", set_gc, 0);
  check_setter("set_adhesion_schapery_gc b, chi", set_gc_b, 0);
  check_setter("set_adhesion_schapery_gc Gc, chi", set_gc_chi, 0);

  /* each input in range, the derived scale not: refused, and the scene keeps what it had */
  setae_scene *s = NULL;
  CHECK(setae_scene_create(&s) == SETAE_OK);
  CHECK(setae_scene_set_fibrillar_c0bar(s, 1, 1) == SETAE_OK);
  CHECK(setae_scene_set_fibrillar_c0bar(s, MAX, MIN) == SETAE_ERR_INVALID); /* k_inf = 1e120 */
  CHECK(setae_scene_k_inf(s) == 1.0);
  CHECK(setae_scene_set_adhesion_schapery_gc(s, MAX, MAX, MIN) == SETAE_ERR_INVALID);
  CHECK(setae_scene_set_adhesion_schapery_gc(s, MIN, MIN, MAX) == SETAE_ERR_INVALID);
  setae_fibril_array f = {MAX, 0.3, MIN, MIN, 4 * MIN, SETAE_LATTICE_SQUARE, NAN};
  CHECK(setae_scene_set_fibrillar(s, &f) == SETAE_ERR_INVALID); /* k_inf ~ 7e118 */
  f.E_inf = 1; /* k_inf ~ 7e58 */
  CHECK(setae_scene_set_fibrillar(s, &f) == SETAE_OK);
  setae_scene_free(&s);
}

static void test_protocol_setters(void) {
  setae_protocol *p = NULL;
  const setae_control dc = SETAE_CONTROL_DISPLACEMENT;
  for (int which = 0; which < 3; which++) {
    for (size_t i = 0; i < sizeof accepted / sizeof accepted[0]; i++) {
      double a[3] = {1, 1, 1};
      a[which] = accepted[i];
      CHECK(setae_protocol_create_step_hold_retract(dc, a[0], a[1], a[2], &p) == SETAE_OK);
      setae_protocol_free(&p);
    }
    for (size_t i = 0; i < sizeof refused / sizeof refused[0]; i++) {
      double a[3] = {1, 1, 1};
      a[which] = refused[i];
      CHECK(setae_protocol_create_step_hold_retract(dc, a[0], a[1], a[2], &p) ==
            SETAE_ERR_INVALID);
      CHECK(p == NULL);
    }
  }
  /* tables: times up to MAX, values 0 or of magnitude in range, resolvable steps */
  static const struct {
    double t1, t2, v1, v2;
    int ok;
  } tab[] = {
      {MIN, 1, 0.1, 0, 1}, {1, MAX, 0.1, 0, 1}, {1, 2, MIN, -MIN, 1}, {1, 2, MAX, -MAX, 1},
      {1, 1 + 2e-12, 0.1, 0, 1}, {1e50, 1.0000000001e50, 1, 0, 1},
      {MIN / 10, 1, 0.1, 0, 0}, {1, MAX * 10, 0.1, 0, 0}, {1, 2, MIN / 10, 0, 0},
      {1, 2, 0.1, -MAX * 10, 0}, {1, 1 + 1e-13, 0.1, 0, 0},
      {1, 1.0000000000000002, 0.1, 0, 0}, /* one ulp */
      {1, 1, 0.1, 0, 0}, {1e50, 1e50 + 1e30, 1, 0, 0},
  };
  for (size_t i = 0; i < sizeof tab / sizeof tab[0]; i++) {
    double t[] = {0, tab[i].t1, tab[i].t2}, v[] = {0, tab[i].v1, tab[i].v2};
    int want = tab[i].ok ? SETAE_OK : SETAE_ERR_INVALID;
    int rc = setae_protocol_create_table(dc, 3, t, v, &p);
    if (rc != want) {
      fprintf(stderr, "table %zu (t = 0, %.17g, %.17g; v = 0, %g, %g): rc = %d, want %d\n", i,
              t[1], t[2], v[1], v[2], rc, want);
      check_failures++;
    }
    setae_protocol_free(&p);
  }
}

static void test_material_setters(void) {
  setae_material *m = NULL;
  static const struct {
    double g, tau;
    int ok;
  } one[] = {
      {1, MIN, 1},      {1, MAX, 1},      {MAX, 1, 1},     {1e-300, 1, 1}, {0, 1, 1},
      {1, MIN / 10, 0}, {1, MAX * 10, 0}, {MAX * 10, 1, 0}, {-1, 1, 0},    {1, -1, 0},
  };
  for (size_t i = 0; i < sizeof one / sizeof one[0]; i++) {
    int rc = setae_material_create_prony(1, &one[i].g, &one[i].tau, &m);
    if ((rc == SETAE_OK) != one[i].ok) {
      fprintf(stderr, "prony g = %g, tau = %g: rc = %d\n", one[i].g, one[i].tau, rc);
      check_failures++;
    }
    setae_material_free(&m);
  }
  /* the sum of the weights is capped: rho = 1/(1 + sum g) >= MIN */
  const double g2[] = {0.6 * MAX, 0.6 * MAX}, tau2[] = {1, 2};
  CHECK(setae_material_create_prony(2, g2, tau2, &m) == SETAE_ERR_INVALID && m == NULL);
  const double g3[] = {0.5 * MAX, 0.5 * MAX};
  CHECK(setae_material_create_prony(2, g3, tau2, &m) == SETAE_OK);
  if (m) CHECK(setae_material_rho(m) >= MIN);
  setae_material_free(&m);
  /* the standard solid: rho in [MIN, 1), tau in range */
  CHECK(setae_material_create_standard_solid(MIN, 1, &m) == SETAE_OK);
  setae_material_free(&m);
  CHECK(setae_material_create_standard_solid(MIN / 10, 1, &m) == SETAE_ERR_INVALID);
  CHECK(setae_material_create_standard_solid(0.5, MIN, &m) == SETAE_OK);
  setae_material_free(&m);
  CHECK(setae_material_create_standard_solid(0.5, MAX, &m) == SETAE_OK);
  setae_material_free(&m);
  CHECK(setae_material_create_standard_solid(0.5, MIN / 10, &m) == SETAE_ERR_INVALID);
  CHECK(setae_material_create_standard_solid(0.5, MAX * 10, &m) == SETAE_ERR_INVALID);
}

/* ---- the scale range through files --------------------------------------------------------- */

#define SR "expected a number in [1e-60, 1e60], got '"
static const file_case scale_cases[] = {
    /* [material] */
    {0, "model = standard-solid\nrho = 0.5\ntau = 1e-60\n", SETAE_OK, 0, NULL, NULL},
    {0, "model = standard-solid\nrho = 0.5\ntau = 1e60\n", SETAE_OK, 0, NULL, NULL},
    {0, "model = standard-solid\nrho = 0.5\ntau = 1e-61\n", SETAE_ERR_INVALID, 3,
     "[material] tau", SR "1e-61'"},
    {0, "model = standard-solid\nrho = 0.5\ntau = 1e61\n", SETAE_ERR_INVALID, 3,
     "[material] tau", SR "1e61'"},
    {0, "model = standard-solid\nrho = 1e-60\ntau = 1\n", SETAE_OK, 0, NULL, NULL},
    {0, "model = standard-solid\nrho = 1e-61\ntau = 1\n", SETAE_ERR_INVALID, 2,
     "[material] rho", "expected a number in [1e-60, 1), got '1e-61'"},
    {0, "model = prony\ng = 1, 2\ntau = 1e-60, 1e60\n", SETAE_OK, 0, NULL, NULL},
    {0, "model = prony\ng = 1, 2\ntau = 1,\n  1e-61\n", SETAE_ERR_INVALID, 4, "[material] tau",
     SR "1e-61'"},
    {0, "model = prony\ng = 5e59, 5e59\ntau = 1, 2\n", SETAE_OK, 0, NULL, NULL},
    {0, "model = prony\ng = 6e59, 6e59\ntau = 1, 2\n", SETAE_ERR_INVALID, 2, "[material] g",
     "expected weights with sum g <= 1e60 (so that rho = 1/(1 + sum g) >= 1e-60), got sum g = "
     "1.2e+60"},
    {0, "model = prony\ng = 1e61\ntau = 1\n", SETAE_ERR_INVALID, 2, "[material] g",
     "expected a number in [0, 1e60], got '1e61'"},
    /* a spectrum whose interconversion failed (SETAE_ERR_ROOT) was blamed on the model key: its
     * tau are now out of range, at the tau key */
    {0, "model = prony\ng = 1, 1\ntau = 1e-200, 1e200\n", SETAE_ERR_INVALID, 3,
     "[material] tau", SR "1e-200'"},
    /* [foundation] */
    {1, "type = winkler\nk_inf = 1e-60\n", SETAE_OK, 0, NULL, NULL},
    {1, "type = winkler\nk_inf = 1e-61\n", SETAE_ERR_INVALID, 2, "[foundation] k_inf",
     SR "1e-61'"},
    {1, "type = winkler\nk_inf = 1e61\n", SETAE_ERR_INVALID, 2, "[foundation] k_inf", SR "1e61'"},
    {1, "type = fibrillar\nE_inf = 1e-60\nc0bar = 1e-60\n", SETAE_OK, 0, NULL, NULL},
    {1, "type = fibrillar\nE_inf = 1e-61\nc0bar = 1\n", SETAE_ERR_INVALID, 2,
     "[foundation] E_inf", SR "1e-61'"},
    {1, "type = fibrillar\nE_inf = 1\nc0bar = 1e61\n", SETAE_ERR_INVALID, 3,
     "[foundation] c0bar", SR "1e61'"},
    {1, "type = fibrillar\nE_inf = 1e-60\nc0bar = 1e60\n", SETAE_ERR_INVALID, 2,
     "[foundation] E_inf", "stiffness k_inf = E_inf/c0bar in [1e-60, 1e60]"},
    {1, "type = fibrillar\nE_inf = 1\nnu = 0.3\nb = 1e-60\nl = 1e-60\nspacing = 4e-60\n"
        "lattice = square\nlambda_s = 1e-60\n",
     SETAE_OK, 0, NULL, NULL},
    {1, "type = fibrillar\nE_inf = 1\nnu = 0.3\nb = 1e-61\nl = 1\nspacing = 1\nlattice = square\n",
     SETAE_ERR_INVALID, 4, "[foundation] b", SR "1e-61'"},
    {1, "type = fibrillar\nE_inf = 1\nnu = 0.3\nb = 1\nl = 1e61\nspacing = 4\nlattice = square\n",
     SETAE_ERR_INVALID, 5, "[foundation] l", SR "1e61'"},
    {1, "type = fibrillar\nE_inf = 1\nnu = 0.3\nb = 1\nl = 1\nspacing = 1e61\nlattice = square\n",
     SETAE_ERR_INVALID, 6, "[foundation] spacing", SR "1e61'"},
    {1, "type = fibrillar\nE_inf = 1\nnu = 0.3\nb = 1\nl = 1\nspacing = 4\nlattice = square\n"
        "lambda_s = 1e-61\n",
     SETAE_ERR_INVALID, 8, "[foundation] lambda_s", SR "1e-61'"},
    /* [punch] */
    {2, "shape = sphere\nR = 1e60\n", SETAE_OK, 0, NULL, NULL},
    {2, "shape = sphere\nR = 1e300\n", SETAE_ERR_INVALID, 2, "[punch] R", SR "1e300'"},
    {2, "shape = sphere\nR = 1e-61\n", SETAE_ERR_INVALID, 2, "[punch] R", SR "1e-61'"},
    /* [protocol] */
    {3, "type = step-hold-retract\ndelta_max = 1e-60\nt_hold = 1e60\nV = 1e-60\n", SETAE_OK, 0,
     NULL, NULL},
    {3, "type = step-hold-retract\ndelta_max = 1e-61\nt_hold = 1\nV = 1\n", SETAE_ERR_INVALID, 2,
     "[protocol] delta_max", SR "1e-61'"},
    {3, "type = step-hold-retract\ndelta_max = 1\nt_hold = 1e100\nV = 1\n", SETAE_ERR_INVALID, 3,
     "[protocol] t_hold", SR "1e100'"},
    {3, "type = step-hold-retract\ndelta_max = 1\nt_hold = 1\nV = 1e100\n", SETAE_ERR_INVALID, 4,
     "[protocol] V", SR "1e100'"},
    {3, "type = step-hold-retract\ncontrol = force\nQ_max = 1e61\nt_hold = 1\nV = 1\n",
     SETAE_ERR_INVALID, 3, "[protocol] Q_max", SR "1e61'"},
    {3, "type = table\npoints = 0:0, 1e-60:1e-60, 1e60:-1e60\n", SETAE_OK, 0, NULL, NULL},
    {3, "type = table\npoints = 0:0, 1:0.1,\n  1e61:0\n", SETAE_ERR_INVALID, 3,
     "[protocol] points", "expected times <= 1e60 and values 0 or of magnitude in [1e-60, 1e60], "
                          "got '1e61:0'"},
    {3, "type = table\npoints = 0:0, 1:1e-61\n", SETAE_ERR_INVALID, 2, "[protocol] points",
     "got '1:1e-61'"},
    {3, "type = table\npoints = 0:0, 1:0.1, 2:-1e61\n", SETAE_ERR_INVALID, 2, "[protocol] points",
     "got '2:-1e61'"},
    {3, "type = table\npoints = 0:0, 1e-61:0.1\n", SETAE_ERR_INVALID, 2, "[protocol] points",
     "strictly increasing, by steps the integrator can resolve, t - t_prev >= max(1e-60, 1e-12 "
     "t) (after t = 0), got '1e-61:0.1'"},
    /* times distinct as written but equal in double, or one ulp apart */
    {3, "type = table\npoints = 0:0, 1:0.1, 1.00000000000000001:0\n", SETAE_ERR_INVALID, 2,
     "[protocol] points", "(after t = 1), got '1.00000000000000001:0'"},
    {3, "type = table\npoints = 0:0, 1:0.1, 1.0000000000000002:0\n", SETAE_ERR_INVALID, 2,
     "[protocol] points", "got '1.0000000000000002:0'"},
    {3, "type = table\npoints = 0:0, 1:0.1, 1.000000000002:0\n", SETAE_OK, 0, NULL, NULL},
    /* [adhesion] */
    {4, "law = slp\ndl_max = 0\n", SETAE_OK, 0, NULL, NULL},
    {4, "law = slp\ndl_max = 1e-60\n", SETAE_OK, 0, NULL, NULL},
    {4, "law = slp\ndl_max = 1e-61\n", SETAE_ERR_INVALID, 2, "[adhesion] dl_max",
     "expected a number >= 0: 0 or in [1e-60, 1e60], got '1e-61'"},
    {4, "law = slp\ndl_max = 1e300\n", SETAE_ERR_INVALID, 2, "[adhesion] dl_max", "got '1e300'"},
    {4, "law = pc\np_c = 1e-60\n", SETAE_OK, 0, NULL, NULL},
    {4, "law = pc\np_c = 1e-300\n", SETAE_ERR_INVALID, 2, "[adhesion] p_c", SR "1e-300'"},
    {4, "law = schapery\np_c = 1e61\n", SETAE_ERR_INVALID, 2, "[adhesion] p_c", SR "1e61'"},
    /* [output] */
    {5, "n = 10\nt_stop = 1e60\n", SETAE_OK, 0, NULL, NULL},
    {5, "n = 10\nt_stop = 1e18\n", SETAE_OK, 0, NULL, NULL},
    {5, "n = 10\nt_stop = 1e61\n", SETAE_ERR_INVALID, 2, "[output] t_stop", SR "1e61'"},
    {5, "n = 10\nt_stop = 1e-61\n", SETAE_ERR_INVALID, 2, "[output] t_stop", SR "1e-61'"},
};

/* Schapery's Gc form needs a fibrillar foundation: its own cases, in a file of their own. */
static void test_gc_files(void) {
  static const struct {
    const char *adh;
    int status, line;
    const char *key, *what;
  } c[] = {
      {"Gc = 1e-60\nb = 1e-60\nchi = 1e-60\n", SETAE_OK, 0, NULL, NULL},
      {"Gc = 1e-61\nb = 1\nchi = 1\n", SETAE_ERR_INVALID, 1, "[adhesion] Gc", SR "1e-61'"},
      {"Gc = 1\nb = 1e61\nchi = 1\n", SETAE_ERR_INVALID, 2, "[adhesion] b", SR "1e61'"},
      {"Gc = 1\nb = 1\nchi = 1e-61\n", SETAE_ERR_INVALID, 3, "[adhesion] chi", SR "1e-61'"},
      {"Gc = 1e-60\nb = 1e-60\nchi = 1e60\n", SETAE_ERR_INVALID, 1, "[adhesion] Gc",
       "critical pressure p_c = sqrt(b E_inf Gc / chi) in [1e-60, 1e60]"},
  };
  for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
    char body[256];
    snprintf(body, sizeof body, "law = schapery\n%s", c[i].adh);
    default_body_foundation_fibrillar(1);
    file_case fc = {4, body, c[i].status, c[i].line + 1, c[i].key, c[i].what};
    run_file_cases(&fc, 1);
    default_body_foundation_fibrillar(0);
  }
}

int main(void) {
  test_output_cap();
  test_scene_setters();
  test_protocol_setters();
  test_material_setters();
  run_file_cases(scale_cases, sizeof scale_cases / sizeof scale_cases[0]);
  test_gc_files();
  CHECK_DONE();
}
