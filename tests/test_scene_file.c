/* test_scene_file.c: setae_scene_load on valid scene files and on every kind of bad one. */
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

/* Writes the path of tests/inputs/<name>, found next to this source file, into buf. */
static void input_path(char *buf, size_t n, const char *name) {
  const char *file = __FILE__;
  const char *slash = strrchr(file, '/');
  if (slash)
    snprintf(buf, n, "%.*s/inputs/%s", (int)(slash - file), file, name);
  else
    snprintf(buf, n, "inputs/%s", name);
}

/* Writes text to a new temporary file whose path is stored in buf; returns 0 on success. */
static int write_temp(char *buf, size_t n, const char *text) {
  const char *dir = getenv("TMPDIR");
  if (!dir || !*dir) dir = "/tmp";
  snprintf(buf, n, "%s/setae_scene_XXXXXX", dir);
  int fd = mkstemp(buf);
  if (fd < 0) return -1;
  FILE *f = fdopen(fd, "w");
  if (!f) {
    close(fd);
    return -1;
  }
  int bad = fputs(text, f) < 0;
  bad |= fclose(f) != 0;
  return bad ? -1 : 0;
}

/* The valid base scene; bad cases replace some of its lines. Line numbers matter. */
static const char *const base_lines[] = {
    /*  1 */ "# base scene for the error cases",
    /*  2 */ "[material]",
    /*  3 */ "model = standard-solid",
    /*  4 */ "rho = 0.5",
    /*  5 */ "tau = 1.0",
    /*  6 */ "[foundation]",
    /*  7 */ "type = winkler",
    /*  8 */ "k_inf = 2.0",
    /*  9 */ "[punch]",
    /* 10 */ "shape = sphere",
    /* 11 */ "R = 10",
    /* 12 */ "[protocol]",
    /* 13 */ "type = step-hold-retract",
    /* 14 */ "delta_max = 0.1",
    /* 15 */ "t_hold = 1",
    /* 16 */ "V = 0.01",
    /* 17 */ "[adhesion]",
    /* 18 */ "law = slp",
    /* 19 */ "dl_max = 0.05",
    /* 20 */ "[output]",
    /* 21 */ "n = 50",
    /* 22 */ "t_stop = 100",
    /* 23 */ "[solver]",
    /* 24 */ "rtol = 1e-8",
};
#define BASE_N ((int)(sizeof base_lines / sizeof base_lines[0]))

/* The base scene with lines from..to (1-based, inclusive) replaced by repl (NULL: deleted;
 * from = BASE_N + 1, to = BASE_N: appended). Returns a malloc'ed string. */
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

typedef struct {
  int from, to;     /* base lines replaced */
  const char *repl; /* replacement (may hold several lines), NULL to delete */
  int status;       /* expected status */
  int line;         /* expected line in the message */
  const char *key;  /* expected in the message: the key or [section] */
  const char *what; /* expected in the message: the complaint */
} bad_case;

/* A fibrillar [foundation] body replacing base lines 7-8: type on line 7, E_inf 8, nu 9, b 10,
 * l 11, spacing 12, lattice 13; later base lines move down by 5. */
#define FIB(nu, b, l, spacing, lattice)                                                     \
  "type = fibrillar\nE_inf = 1\nnu = " nu "\nb = " b "\nl = " l "\nspacing = " spacing \
  "\nlattice = " lattice
#define FIB_OK FIB("0.3", "0.5", "4", "2", "square")
/* Base lines 9-17 ([punch] to the [adhesion] header). FIB_OK "\n" MID "\n" ... replacing base
 * lines 7-19 puts [adhesion] on line 22, FIB_ADH's law on 23 and its keys on 24, 25, ... */
#define MID                                                                                \
  "[punch]\nshape = sphere\nR = 10\n[protocol]\ntype = step-hold-retract\ndelta_max = 0.1\n" \
  "t_hold = 1\nV = 0.01\n[adhesion]"
#define FIB_ADH(keys) FIB_OK "\n" MID "\nlaw = schapery\n" keys

static const bad_case bad_cases[] = {
    /* syntax, unknown, missing */
    {23, 24, "[solvr]\nrtol = 1e-8", SETAE_ERR_PARSE, 23, "[solvr]", "unknown section"},
    {25, 24, "[extra]", SETAE_ERR_PARSE, 25, "[extra]", "unknown section"},
    {8, 8, "k_infinity = 2", SETAE_ERR_PARSE, 8, "k_infinity", "unknown key"},
    {8, 8, "k_inf = 1.2.3", SETAE_ERR_PARSE, 8, "k_inf", "expected a number in [1e-60, 1e60], got '1.2.3'"},
    {8, 8, "k_inf =", SETAE_ERR_PARSE, 8, "k_inf", "expected a number in [1e-60, 1e60], got ''"},
    {8, 8, "k_inf = abc", SETAE_ERR_PARSE, 8, "k_inf", "got 'abc'"},
    {8, 8, "k_inf = 1e", SETAE_ERR_PARSE, 8, "k_inf", "got '1e'"},
    {8, 8, "k_inf = 0x10", SETAE_ERR_PARSE, 8, "k_inf", "got '0x10'"},
    {8, 8, "k_inf = 2.0 mm", SETAE_ERR_PARSE, 8, "k_inf", "got '2.0 mm'"},
    {8, 8, "k_inf = 2.0;x", SETAE_ERR_PARSE, 8, "k_inf", "got '2.0;x'"},
    {8, 8, "k_inf = 2.0, 3.0", SETAE_ERR_PARSE, 8, "k_inf", "got '2.0, 3.0'"},
    {8, 8, "k_inf = nan", SETAE_ERR_PARSE, 8, "k_inf", "expected a finite number"},
    {8, 8, "k_inf = inf", SETAE_ERR_PARSE, 8, "k_inf", "expected a finite number"},
    {8, 8, "k_inf = -inf", SETAE_ERR_PARSE, 8, "k_inf", "expected a finite number"},
    {8, 8, "k_inf = Infinity", SETAE_ERR_PARSE, 8, "k_inf", "expected a finite number"},
    {8, 8, "k_inf = 1e999", SETAE_ERR_PARSE, 8, "k_inf", "expected a finite number"},
    {11, 11, NULL, SETAE_ERR_PARSE, 9, "[punch] R", "missing required key"},
    {3, 3, NULL, SETAE_ERR_PARSE, 2, "[material] model", "missing required key"},
    {14, 14, NULL, SETAE_ERR_PARSE, 12, "delta_max", "missing required key"},
    /* a missing section is reported at the last line of the file, where it could go */
    {9, 11, NULL, SETAE_ERR_PARSE, 21, "[punch]", "missing required section"},
    {20, 22, NULL, SETAE_ERR_PARSE, 21, "[output]", "missing required section"},
    {5, 5, "rho = 0.6", SETAE_ERR_PARSE, 5, "rho", "duplicate key"},
    {7, 7, "type = winkler\ntype = winkler", SETAE_ERR_PARSE, 8, "type", "duplicate key"},
    {20, 20, "[output]\nn = 3\n[output]", SETAE_ERR_PARSE, 22, "[output]", "duplicate section"},
    {1, 1, "rho = 0.5", SETAE_ERR_PARSE, 1, "rho", "[section] header"},
    {8, 8, "k_inf 2.0", SETAE_ERR_PARSE, 8, "k_inf 2.0", "expected 'key = value'"},
    {9, 9, "[punch", SETAE_ERR_PARSE, 9, "[punch", "expected ']'"},
    {9, 9, "[punch] x", SETAE_ERR_PARSE, 9, "[punch] x", "after ']'"},
    {4, 4, "rho = 0.5\n  0.6", SETAE_ERR_PARSE, 5, "rho", "single line"},
    /* an indented line continues the previous key, even if it looks like a key */
    {4, 4, "  rho = 0.5", SETAE_ERR_PARSE, 4, "[material] model", "got 'rho = 0.5'"},
    {5, 5, "tau = 1.0,\n  2.0", SETAE_ERR_PARSE, 6, "tau", "single value"},
    /* out of range */
    {4, 4, "rho = 1.5", SETAE_ERR_INVALID, 4, "[material] rho",
     "expected a number in [1e-60, 1), got '1.5'"},
    {4, 4, "rho = 0", SETAE_ERR_INVALID, 4, "rho", "[1e-60, 1)"},
    {4, 4, "rho = 1", SETAE_ERR_INVALID, 4, "rho", "[1e-60, 1)"},
    {5, 5, "tau = 0", SETAE_ERR_INVALID, 5, "tau", "in [1e-60, 1e60]"},
    {5, 5, "tau = -2", SETAE_ERR_INVALID, 5, "tau", "in [1e-60, 1e60]"},
    {3, 5, "model = prony\ng = 0.5, -0.1\ntau = 1, 2", SETAE_ERR_INVALID, 4, "[material] g",
     "expected a number in [0, 1e60], got '-0.1'"},
    {3, 5, "model = prony\ng = 0.5,\n  0.2,\n  -1\ntau = 1, 2, 3", SETAE_ERR_INVALID, 6, "g",
     "got '-1'"},
    {3, 5, "model = prony\ng = 0.5, 0.1\ntau = 1, 0", SETAE_ERR_INVALID, 5, "tau", "in [1e-60, 1e60]"},
    {3, 5, "model = prony\ng = 0.5, 0.1\ntau = 1, 2, 3", SETAE_ERR_INVALID, 5, "tau",
     "as many as g"},
    {3, 5, "model = prony\ng = 0.5, 0.1\ntau = 1", SETAE_ERR_INVALID, 5, "tau", "as many as g"},
    {3, 5, "model = prony\ng = 0.5,, 0.1\ntau = 1, 2", SETAE_ERR_PARSE, 4, "g", "got ''"},
    {3, 5, "model = prony\ng = 0.5, 0.1,\ntau = 1, 2", SETAE_ERR_PARSE, 4, "g", "got ''"},
    {8, 8, "k_inf = 0", SETAE_ERR_INVALID, 8, "k_inf", "in [1e-60, 1e60]"},
    {8, 8, "k_inf = -1e3", SETAE_ERR_INVALID, 8, "k_inf", "in [1e-60, 1e60]"},
    {11, 11, "R = -1", SETAE_ERR_INVALID, 11, "[punch] R", "in [1e-60, 1e60]"},
    {11, 11, "R = 0", SETAE_ERR_INVALID, 11, "R", "in [1e-60, 1e60]"},
    {16, 16, "V = 0", SETAE_ERR_INVALID, 16, "[protocol] V", "in [1e-60, 1e60]"},
    {14, 14, "delta_max = 0", SETAE_ERR_INVALID, 14, "delta_max", "in [1e-60, 1e60]"},
    {15, 15, "t_hold = -1", SETAE_ERR_INVALID, 15, "t_hold", "in [1e-60, 1e60]"},
    {19, 19, "dl_max = -0.1", SETAE_ERR_INVALID, 19, "dl_max", ">= 0"},
    {21, 21, "n = 1", SETAE_ERR_INVALID, 21, "[output] n", "integer >= 2"},
    {21, 21, "n = 2.5", SETAE_ERR_INVALID, 21, "n", "integer >= 2"},
    {21, 21, "n = -3", SETAE_ERR_INVALID, 21, "n", "integer >= 2"},
    {21, 21, "n = ten", SETAE_ERR_PARSE, 21, "n", "integer >= 2"},
    {22, 22, "t_stop = 0", SETAE_ERR_INVALID, 22, "t_stop", "in [1e-60, 1e60]"},
    {24, 24, "rtol = 0.1", SETAE_ERR_INVALID, 24, "rtol", "[1e-14, 1e-2]"},
    {24, 24, "rtol = 1e-15", SETAE_ERR_INVALID, 24, "rtol", "[1e-14, 1e-2]"},
    /* tables */
    {13, 16, "type = table\npoints = 0:0, 2:0.1, 1:0", SETAE_ERR_INVALID, 14, "points",
     "strictly increasing"},
    {13, 16, "type = table\npoints = 0:0, 1:0.1,\n   1:0", SETAE_ERR_INVALID, 15, "points",
     "strictly increasing"},
    {13, 16, "type = table\npoints = 0.5:0, 1:0.1", SETAE_ERR_INVALID, 14, "points",
     "first time to be 0"},
    {13, 16, "type = table\npoints = 0:0.1", SETAE_ERR_INVALID, 14, "points", "at least 2"},
    {13, 16, "type = table\npoints = 0:0, 1", SETAE_ERR_PARSE, 14, "points", "t:delta"},
    {13, 16, "type = table\npoints = 0:0, 1:x", SETAE_ERR_PARSE, 14, "points", "got '1:x'"},
    {13, 16, "type = table\npoints = 0:0, 1:2:3", SETAE_ERR_PARSE, 14, "points", "t:delta"},
    {13, 16, "type = table\npoints = 0:0, :1", SETAE_ERR_PARSE, 14, "points", "t:delta"},
    {13, 16, "type = table\npoints = 0:0, 1:nan", SETAE_ERR_PARSE, 14, "points", "finite"},
    {13, 16, "type = table", SETAE_ERR_PARSE, 12, "points", "missing required key"},
    /* unknown choices */
    {3, 3, "model = maxwell", SETAE_ERR_PARSE, 3, "[material] model", "got 'maxwell'"},
    {7, 7, "type = pasternak", SETAE_ERR_PARSE, 7, "[foundation] type", "got 'pasternak'"},
    {10, 10, "shape = ellipsoid", SETAE_ERR_PARSE, 10, "[punch] shape",
     "expected 'sphere', 'flat', 'cone' or 'power', got 'ellipsoid'"},
    {13, 13, "type = ramp", SETAE_ERR_PARSE, 13, "[protocol] type", "got 'ramp'"},
    {18, 18, "law = jkr", SETAE_ERR_PARSE, 18, "law", "got 'jkr'"},
    {13, 13, "type = step-hold-retract\ncontrol = velocity", SETAE_ERR_PARSE, 14, "control",
     "got 'velocity'"},
    /* keys of the other variant */
    {3, 3, "model = prony\ng = 1", SETAE_ERR_PARSE, 5, "rho", "key not used by model = prony"},
    {3, 3, "g = 1\nmodel = standard-solid", SETAE_ERR_PARSE, 3, "g",
     "key not used by model = standard-solid"},
    {13, 13, "type = table\npoints = 0:0, 1:0", SETAE_ERR_PARSE, 15, "delta_max",
     "key not used by type = table"},
    {16, 16, "V = 0.01\npoints = 0:0, 1:0", SETAE_ERR_PARSE, 17, "points",
     "key not used by type = step-hold-retract"},
    {18, 18, "law = none", SETAE_ERR_PARSE, 19, "dl_max", "key not used by law = none"},
    {18, 19, "law = slp", SETAE_ERR_PARSE, 17, "dl_max", "missing required key"},
    /* fibrillar foundation: ranges */
    {7, 8, FIB("0.3", "0", "4", "2", "square"), SETAE_ERR_INVALID, 10, "[foundation] b",
     "expected a number in [1e-60, 1e60], got '0'"},
    {7, 8, FIB("0.3", "-0.5", "4", "2", "square"), SETAE_ERR_INVALID, 10, "[foundation] b",
     "in [1e-60, 1e60]"},
    {7, 8, FIB("0.3", "0.5", "0", "2", "square"), SETAE_ERR_INVALID, 11, "[foundation] l",
     "expected a number in [1e-60, 1e60], got '0'"},
    {7, 8, FIB("0.3", "0.5", "-4", "2", "square"), SETAE_ERR_INVALID, 11, "[foundation] l",
     "in [1e-60, 1e60]"},
    {7, 8, FIB("0.3", "0.5", "4", "0", "square"), SETAE_ERR_INVALID, 12, "[foundation] spacing",
     "expected a number in [1e-60, 1e60], got '0'"},
    {7, 8, FIB("0.3", "0.5", "4", "-2", "square"), SETAE_ERR_INVALID, 12, "[foundation] spacing",
     "in [1e-60, 1e60]"},
    {7, 8, FIB("0.3", "0.5", "4", "1", "square"), SETAE_ERR_INVALID, 12, "[foundation] spacing",
     "expected a number > 2b = 1 (pillars of radius b = 0.5 must not overlap), got '1'"},
    {7, 8, FIB("0.3", "0.5", "4", "0.8", "hexagonal"), SETAE_ERR_INVALID, 12,
     "[foundation] spacing", "> 2b = 1"},
    {7, 8, FIB("-0.1", "0.5", "4", "2", "square"), SETAE_ERR_INVALID, 9, "[foundation] nu",
     "expected a number in [0, 0.5], got '-0.1'"},
    {7, 8, FIB("0.51", "0.5", "4", "2", "square"), SETAE_ERR_INVALID, 9, "[foundation] nu",
     "in [0, 0.5]"},
    {7, 8, FIB("half", "0.5", "4", "2", "square"), SETAE_ERR_PARSE, 9, "[foundation] nu",
     "got 'half'"},
    {7, 8, FIB_OK "\nlambda_s = 0", SETAE_ERR_INVALID, 14, "[foundation] lambda_s", "in [1e-60, 1e60]"},
    {7, 8, "type = fibrillar\nE_inf = 0\nc0bar = 3", SETAE_ERR_INVALID, 8, "[foundation] E_inf",
     "in [1e-60, 1e60]"},
    {7, 8, "type = fibrillar\nE_inf = 1\nc0bar = -3", SETAE_ERR_INVALID, 9,
     "[foundation] c0bar", "in [1e-60, 1e60]"},
    /* numbers in the scale range whose k_inf = E_inf / c0bar is not */
    {7, 8, "type = fibrillar\nE_inf = 1e60\nc0bar = 1e-60", SETAE_ERR_INVALID, 8,
     "[foundation] E_inf", "stiffness k_inf = E_inf/c0bar in [1e-60, 1e60]"},
    /* fibrillar foundation: choices, conflicts, missing keys */
    {7, 8, FIB("0.3", "0.5", "4", "2", "triangular"), SETAE_ERR_PARSE, 13,
     "[foundation] lattice", "expected 'square' or 'hexagonal', got 'triangular'"},
    {7, 8, FIB_OK "\nc0bar = 3", SETAE_ERR_PARSE, 14, "[foundation] c0bar",
     "key not used when the pillar geometry is given (nu on line 9)"},
    {7, 8, "type = fibrillar\nE_inf = 1\nc0bar = 3\nb = 0.5", SETAE_ERR_PARSE, 10,
     "[foundation] b", "key not used when c0bar is given (line 9)"},
    {7, 8, "type = fibrillar\nE_inf = 1\nc0bar = 3\nlambda_s = 1", SETAE_ERR_PARSE, 10,
     "[foundation] lambda_s", "key not used when c0bar is given"},
    {7, 8, FIB_OK "\nk_inf = 2", SETAE_ERR_PARSE, 14, "[foundation] k_inf",
     "key not used by type = fibrillar"},
    {7, 8, "k_inf = 2\n" FIB_OK, SETAE_ERR_PARSE, 7, "[foundation] k_inf",
     "key not used by type = fibrillar"},
    {8, 8, "k_inf = 2.0\nspacing = 3\nb = 1", SETAE_ERR_PARSE, 9, "[foundation] spacing",
     "key not used by type = winkler"},
    {8, 8, "k_inf = 2.0\nc0bar = 3", SETAE_ERR_PARSE, 9, "[foundation] c0bar",
     "key not used by type = winkler"},
    {7, 8, "type = fibrillar\nc0bar = 3", SETAE_ERR_PARSE, 6, "[foundation] E_inf",
     "missing required key for type = fibrillar"},
    {7, 8, "type = fibrillar\nE_inf = 1", SETAE_ERR_PARSE, 6, "[foundation] nu",
     "missing required key for type = fibrillar (unless c0bar is given)"},
    {7, 8, "type = fibrillar\nE_inf = 1\nnu = 0.3\nb = 0.5\nl = 4\nlattice = square",
     SETAE_ERR_PARSE, 6, "[foundation] spacing", "missing required key"},
    {7, 8, "type = fibrillar\nE_inf = 1\nnu = 0.3\nb = 0.5\nl = 4\nspacing = 2",
     SETAE_ERR_PARSE, 6, "[foundation] lattice", "missing required key"},
    {7, 8, "type = fibrillar", SETAE_ERR_PARSE, 6, "[foundation] E_inf", "missing required key"},
    {7, 8, "type = fibrillar\nE_inf = 1\nmodulus = 3", SETAE_ERR_PARSE, 9, "modulus",
     "unknown key, expected type, k_inf, E_inf, nu, b, l, spacing, lattice, lambda_s, c0bar, "
     "backing, H, radius, patch, nx, ny or sites"},
    /* force control */
    {14, 14, "Q_max = 0.1", SETAE_ERR_PARSE, 14, "[protocol] Q_max",
     "key not used by control = displacement (the default"},
    {13, 13, "type = step-hold-retract\ncontrol = displacement\nQ_max = 0.1", SETAE_ERR_PARSE,
     15, "[protocol] Q_max", "key not used by control = displacement"},
    {13, 13, "type = step-hold-retract\ncontrol = force", SETAE_ERR_PARSE, 15,
     "[protocol] delta_max", "key not used by control = force"},
    {13, 14, "type = step-hold-retract\ncontrol = force", SETAE_ERR_PARSE, 12,
     "[protocol] Q_max", "missing required key for type = step-hold-retract with control = force"},
    {13, 14, "type = step-hold-retract\ncontrol = force\nQ_max = 0", SETAE_ERR_INVALID, 15,
     "[protocol] Q_max", "expected a number in [1e-60, 1e60], got '0'"},
    {13, 16, "type = table\ncontrol = force\npoints = 0:-0.1, 1:0.5", SETAE_ERR_INVALID, 15,
     "[protocol] points", "expected a force table that starts at Q >= 0, got '0:-0.1'"},
    {13, 16, "type = table\ncontrol = force\npoints =\n  0:-1, 1:0.5", SETAE_ERR_INVALID, 16,
     "[protocol] points", "expected a force table that starts at Q >= 0, got '0:-1'"},
    {13, 16, "type = table\ncontrol = force\npoints = 0:0, 1", SETAE_ERR_PARSE, 15,
     "[protocol] points", "expected a pair t:Q of numbers, got '1'"},
    {13, 16, "type = table\ncontrol = force\npoints = 0:0", SETAE_ERR_INVALID, 15,
     "[protocol] points", "at least 2 pairs t:Q"},
    {13, 16, "type = table\ncontrol = force\nQ_max = 1\npoints = 0:0, 1:1", SETAE_ERR_PARSE, 15,
     "[protocol] Q_max", "key not used by type = table"},
    {13, 13, "type = step-hold-retract\ncontrol = torque", SETAE_ERR_PARSE, 14,
     "[protocol] control", "expected 'displacement' or 'force', got 'torque'"},
    /* rejected by setae_scene_check, but about the law: reported at the law key */
    {13, 16, "type = table\ncontrol = force\npoints = 0:0, 1:0.5, 2:0", SETAE_ERR_UNSUPPORTED,
     17, "[adhesion] law",
     "expected law = none with a force table that unloads (a force table that unloads can only "
     "be combined with law = none"},
    {13, 16, "type = table\ncontrol = force\npoints = 0:0.2, 1:0.5, 2:0.5, 3:0.4",
     SETAE_ERR_UNSUPPORTED, 17, "[adhesion] law", "), got 'slp'"},
    {13, 19, "type = table\ncontrol = force\npoints = 0:0, 1:0.5, 2:0\n[adhesion]\nlaw = pc\n"
             "p_c = 0.1",
     SETAE_ERR_UNSUPPORTED, 17, "[adhesion] law",
     "expected law = none with a force table that unloads (a force table that unloads can only "
     "be combined with law = none"},
    {13, 19, "type = table\ncontrol = force\npoints = 0:0, 1:0.5, 2:0\n[adhesion]\nlaw = pc\n"
             "p_c = 0.1",
     SETAE_ERR_UNSUPPORTED, 17, "[adhesion] law", "), got 'pc'"},
    {13, 19, "type = table\ncontrol = force\npoints = 0:0, 1:0.5, 2:0\n[adhesion]\n"
             "law = schapery\np_c = 0.1",
     SETAE_ERR_UNSUPPORTED, 17, "[adhesion] law", "), got 'schapery'"},
    /* adhesion laws pc and schapery: ranges */
    {18, 19, "law = pc\np_c = 0", SETAE_ERR_INVALID, 19, "[adhesion] p_c",
     "expected a number in [1e-60, 1e60], got '0'"},
    {18, 19, "law = pc\np_c = -0.1", SETAE_ERR_INVALID, 19, "[adhesion] p_c", "in [1e-60, 1e60]"},
    {18, 19, "law = pc\np_c = nan", SETAE_ERR_PARSE, 19, "[adhesion] p_c",
     "expected a finite number in [1e-60, 1e60], got 'nan'"},
    {18, 19, "law = schapery\np_c = 0", SETAE_ERR_INVALID, 19, "[adhesion] p_c",
     "expected a number in [1e-60, 1e60], got '0'"},
    {18, 19, "law = schapery\np_c = nan", SETAE_ERR_PARSE, 19, "[adhesion] p_c",
     "expected a finite number in [1e-60, 1e60], got 'nan'"},
    {7, 19, FIB_ADH("Gc = 0\nb = 0.5\nchi = 2"), SETAE_ERR_INVALID, 24, "[adhesion] Gc",
     "expected a number in [1e-60, 1e60], got '0'"},
    {7, 19, FIB_ADH("Gc = -0.04\nb = 0.5\nchi = 2"), SETAE_ERR_INVALID, 24, "[adhesion] Gc",
     "in [1e-60, 1e60]"},
    {7, 19, FIB_ADH("Gc = 0.04\nb = 0\nchi = 2"), SETAE_ERR_INVALID, 25, "[adhesion] b",
     "expected a number in [1e-60, 1e60], got '0'"},
    {7, 19, FIB_ADH("Gc = 0.04\nb = -0.5\nchi = 2"), SETAE_ERR_INVALID, 25, "[adhesion] b",
     "in [1e-60, 1e60]"},
    {7, 19, FIB_ADH("Gc = 0.04\nb = 0.5\nchi = 0"), SETAE_ERR_INVALID, 26, "[adhesion] chi",
     "expected a number in [1e-60, 1e60], got '0'"},
    {7, 19, FIB_ADH("Gc = 0.04\nb = 0.5\nchi = -2"), SETAE_ERR_INVALID, 26, "[adhesion] chi",
     "in [1e-60, 1e60]"},
    {7, 19, FIB_ADH("Gc = 0.04\nb = 0.5\nchi = inf"), SETAE_ERR_PARSE, 26, "[adhesion] chi",
     "expected a finite number in [1e-60, 1e60]"},
    /* numbers in the scale range whose p_c = sqrt(b E_inf Gc / chi) is not */
    /* (b is the foundation's 0.5: [adhesion] b may not contradict it, issue 21) */
    {7, 19, FIB_ADH("Gc = 1e-60\nb = 0.5\nchi = 1e60"), SETAE_ERR_INVALID, 24,
     "[adhesion] Gc", "critical pressure p_c = sqrt(b E_inf Gc / chi) in [1e-60, 1e60]"},
    /* adhesion laws pc and schapery: choices, conflicts, missing keys */
    {18, 18, "law = griffith", SETAE_ERR_PARSE, 18, "[adhesion] law",
     "expected 'none', 'slp', 'pc' or 'schapery', got 'griffith'"},
    {18, 19, "law = schapery\np_c = 0.1\nGc = 0.04", SETAE_ERR_PARSE, 20, "[adhesion] Gc",
     "key not used when p_c is given (line 19)"},
    {18, 19, "law = schapery\nGc = 0.04\np_c = 0.1", SETAE_ERR_PARSE, 20, "[adhesion] p_c",
     "key not used when Gc, b or chi is given (Gc on line 19)"},
    {7, 19, FIB_ADH("chi = 2\np_c = 0.1\nGc = 0.04\nb = 0.5"), SETAE_ERR_PARSE, 25,
     "[adhesion] p_c", "key not used when Gc, b or chi is given (chi on line 24)"},
    {7, 19, FIB_ADH("p_c = 0.1\nb = 0.5\nGc = 0.04\nchi = 2"), SETAE_ERR_PARSE, 25,
     "[adhesion] b", "key not used when p_c is given (line 24)"},
    {7, 19, FIB_ADH("Gc = 0.04\nb = 0.5"), SETAE_ERR_PARSE, 22, "[adhesion] chi",
     "missing required key for law = schapery (unless p_c is given)"},
    {7, 19, FIB_ADH("chi = 2"), SETAE_ERR_PARSE, 22, "[adhesion] Gc",
     "missing required key for law = schapery (unless p_c is given)"},
    {18, 19, "law = schapery", SETAE_ERR_PARSE, 17, "[adhesion] p_c",
     "missing required key for law = schapery (or Gc, b and chi)"},
    {18, 19, "law = pc", SETAE_ERR_PARSE, 17, "[adhesion] p_c", "missing required key for law = pc"},
    {18, 19, "law = schapery\nb = 0.5\nGc = 0.04\nchi = 2", SETAE_ERR_PARSE, 20, "[adhesion] Gc",
     "expected p_c with a Winkler foundation (Gc, b and chi need E_inf: use type = fibrillar), "
     "got '0.04'"},
    /* keys of the other laws */
    {18, 18, "law = schapery\np_c = 0.1", SETAE_ERR_PARSE, 20, "[adhesion] dl_max",
     "key not used by law = schapery"},
    {18, 18, "law = pc\np_c = 0.1", SETAE_ERR_PARSE, 20, "[adhesion] dl_max",
     "key not used by law = pc"},
    {18, 18, "law = slp\np_c = 0.1", SETAE_ERR_PARSE, 19, "[adhesion] p_c",
     "key not used by law = slp"},
    {18, 18, "law = slp\nchi = 2", SETAE_ERR_PARSE, 19, "[adhesion] chi",
     "key not used by law = slp"},
    {18, 19, "law = pc\np_c = 0.1\nGc = 0.04", SETAE_ERR_PARSE, 20, "[adhesion] Gc",
     "key not used by law = pc"},
    {18, 19, "law = none\nb = 0.5", SETAE_ERR_PARSE, 19, "[adhesion] b",
     "key not used by law = none"},
    {18, 19, "law = pc\np_c = 0.1\nG_c = 0.04", SETAE_ERR_PARSE, 20, "G_c",
     "unknown key, expected law, dl_max, p_c, Gc, b, chi, P_c, strength, m, cv or seed"},
};

/* Loads text from a temporary file and checks status, *out == NULL and the message. */
static void run_bad(const bad_case *c, int index) {
  char *text = patched(c->from, c->to, c->repl);
  char path[512], err[512], want_line[600];
  CHECK(text != NULL);
  if (!text || write_temp(path, sizeof path, text) != 0) {
    fprintf(stderr, "case %d: cannot write the temporary file\n", index);
    check_failures++;
    free(text);
    return;
  }
  void *sentinel = malloc(1);
  setae_scene *s = sentinel; /* must be reset to NULL */
  memset(err, 'x', sizeof err);
  int rc = setae_scene_load(path, &s, err, sizeof err);
  snprintf(want_line, sizeof want_line, "%s:%d: ", path, c->line);
  int ok = rc == c->status && s == NULL && sentinel && strstr(err, want_line) == err &&
           strstr(err, c->key) != NULL && strstr(err, c->what) != NULL &&
           strchr(err, '\n') == NULL;
  if (getenv("SETAE_TEST_VERBOSE")) printf("case %2d: %s\n", index, err);
  if (!ok) {
    fprintf(stderr, "case %d (line %d: %s): rc = %d (want %d), err = \"%s\"\n", index, c->from,
            c->repl ? c->repl : "<deleted>", rc, c->status, err);
    check_failures++;
  }
  if (rc == SETAE_OK) setae_scene_free(&s);
  free(sentinel);
  unlink(path);
  free(text);
}

/* Loads text from a temporary file; returns the status, the scene in *out. */
static int load_text(const char *text, setae_scene **out, char *err, size_t errlen) {
  char path[512];
  if (write_temp(path, sizeof path, text) != 0) return -100;
  int rc = setae_scene_load(path, out, err, errlen);
  unlink(path);
  return rc;
}

static void test_standard_solid_file(void) {
  char path[1024], err[512];
  setae_scene *s = NULL;
  input_path(path, sizeof path, "scene_standard_solid.ini");
  int rc = setae_scene_load(path, &s, err, sizeof err);
  if (rc != SETAE_OK) fprintf(stderr, "%s\n", err);
  CHECK(rc == SETAE_OK);
  CHECK(s != NULL);
  if (!s) return;
  const setae_material *m = setae_scene_material(s);
  CHECK(m != NULL);
  CHECK(setae_material_nterms(m) == 1);
  CHECK_CLOSE(setae_material_rho(m), 0.25, 1e-14);
  CHECK_CLOSE(setae_material_tau(m)[0], 2.0, 1e-14);
  CHECK_CLOSE(setae_material_g(m)[0], 3.0, 1e-14);
  CHECK(setae_scene_foundation(s) == SETAE_FOUNDATION_WINKLER);
  CHECK_CLOSE(setae_scene_k_inf(s), 3.5, 0);
  CHECK_CLOSE(setae_scene_R(s), 10, 0);
  const setae_protocol *p = setae_scene_protocol(s);
  CHECK(p != NULL);
  CHECK(setae_protocol_is_step_hold_retract(p) == 1);
  CHECK(setae_protocol_control(p) == SETAE_CONTROL_DISPLACEMENT);
  CHECK_CLOSE(setae_protocol_retract_speed(p), 0.02, 0);
  CHECK_CLOSE(setae_protocol_t_unload(p), 5, 0);
  CHECK_CLOSE(setae_protocol_value(p, 1.0), 0.1, 1e-15);
  CHECK(setae_scene_adhesion(s) == SETAE_ADHESION_SLP);
  CHECK_CLOSE(setae_scene_dl_max(s), 0.05, 0);
  CHECK(setae_scene_output_n(s) == 101);
  CHECK_CLOSE(setae_scene_t_stop(s), 40, 0);
  CHECK_CLOSE(setae_scene_rtol(s), 1e-9, 0);
  setae_scene_free(&s);
  CHECK(s == NULL);
}

static void test_prony_file(void) {
  char path[1024], err[512];
  setae_scene *s = NULL;
  input_path(path, sizeof path, "scene_prony.ini");
  int rc = setae_scene_load(path, &s, err, sizeof err);
  if (rc != SETAE_OK) fprintf(stderr, "%s\n", err);
  CHECK(rc == SETAE_OK);
  if (!s) return;
  const setae_material *m = setae_scene_material(s);
  CHECK(setae_material_nterms(m) == 3);
  if (setae_material_nterms(m) == 3) { /* stored sorted by tau descending */
    CHECK_CLOSE(setae_material_tau(m)[0], 100, 0);
    CHECK_CLOSE(setae_material_tau(m)[1], 10, 0);
    CHECK_CLOSE(setae_material_tau(m)[2], 1, 0);
    CHECK_CLOSE(setae_material_g(m)[0], 0.5, 0);
    CHECK_CLOSE(setae_material_g(m)[1], 1.5, 0);
    CHECK_CLOSE(setae_material_g(m)[2], 2.0, 0);
  }
  CHECK_CLOSE(setae_material_rho(m), 1.0 / 5.0, 1e-14);
  CHECK_CLOSE(setae_scene_k_inf(s), 1e3, 0);
  CHECK_CLOSE(setae_scene_R(s), 2.5, 0);
  CHECK_CLOSE(setae_protocol_retract_speed(setae_scene_protocol(s)), 1e-3, 0);
  CHECK_CLOSE(setae_protocol_t_unload(setae_scene_protocol(s)), 20, 0);
  CHECK(setae_scene_adhesion(s) == SETAE_ADHESION_NONE);
  CHECK(setae_scene_output_n(s) == 2);
  CHECK(isnan(setae_scene_t_stop(s)));
  CHECK_CLOSE(setae_scene_rtol(s), 1e-8, 0); /* the documented default */
  setae_scene_free(&s);
}

static void test_table_file(void) {
  char path[1024], err[512];
  setae_scene *s = NULL;
  input_path(path, sizeof path, "scene_table.ini");
  int rc = setae_scene_load(path, &s, err, sizeof err);
  if (rc != SETAE_OK) fprintf(stderr, "%s\n", err);
  CHECK(rc == SETAE_OK);
  if (!s) return;
  const setae_protocol *p = setae_scene_protocol(s);
  CHECK(setae_protocol_is_step_hold_retract(p) == 0);
  CHECK(setae_protocol_nknots(p) == 4);
  if (setae_protocol_nknots(p) == 4) {
    const double t[] = {0, 1, 3, 4.5}, d[] = {0, 0.1, 0.1, 0};
    for (size_t i = 0; i < 4; i++) {
      CHECK_CLOSE(setae_protocol_knot_times(p)[i], t[i], 0);
      CHECK_CLOSE(setae_protocol_knot_values(p)[i], d[i], 0);
    }
  }
  CHECK_CLOSE(setae_protocol_t_final(p), 4.5, 0);
  CHECK(setae_scene_adhesion(s) == SETAE_ADHESION_SLP);
  CHECK_CLOSE(setae_scene_dl_max(s), 0, 0);
  CHECK(setae_scene_output_n(s) == 11);
  setae_scene_free(&s);
}

/* Geometry file: hexagonal lattice, lambda_s = 2b by default; force step-hold-retract. */
static void test_fibrillar_file(void) {
  char path[1024], err[512];
  setae_scene *s = NULL;
  input_path(path, sizeof path, "scene_fibrillar.ini");
  int rc = setae_scene_load(path, &s, err, sizeof err);
  if (rc != SETAE_OK) fprintf(stderr, "%s\n", err);
  CHECK(rc == SETAE_OK);
  if (!s) return;
  /* E_inf = 2.5, nu = 0.5, b = 1.5, l = 6, spacing = 4, hexagonal, by hand: */
  const double pi = 3.14159265358979323846;
  const double lambda_f = pi * 1.5 * 1.5 * (1 - 0.25) / 6; /* = 0.28125 pi */
  const double lambda_s = 3.0;                             /* 2b */
  const double c0 = 1 / lambda_f + 1 / lambda_s;
  const double A_e = sqrt(3.0) / 2 * 16; /* = 8 sqrt(3) */
  const double c0bar = c0 * A_e;
  const double k_inf = 2.5 / c0bar;
  CHECK(setae_scene_foundation(s) == SETAE_FOUNDATION_FIBRILLAR);
  setae_fibrillar_derived d;
  CHECK(setae_scene_fibrillar(s, &d) == SETAE_OK);
  CHECK_CLOSE(d.lambda_f, 0.28125 * pi, 1e-14);
  CHECK_CLOSE(d.lambda_f, lambda_f, 1e-14);
  CHECK_CLOSE(d.lambda_s, lambda_s, 1e-15);
  CHECK_CLOSE(d.c0, c0, 1e-14);
  CHECK_CLOSE(d.A_e, 8 * sqrt(3.0), 1e-14);
  CHECK_CLOSE(d.c0bar, c0bar, 1e-14);
  CHECK_CLOSE(d.k_inf, k_inf, 1e-14);
  CHECK_CLOSE(d.E_inf, 2.5, 0);
  CHECK(d.from_geometry == 1);
  CHECK_CLOSE(setae_scene_k_inf(s), k_inf, 1e-14);
  const setae_protocol *p = setae_scene_protocol(s);
  CHECK(setae_protocol_control(p) == SETAE_CONTROL_FORCE);
  CHECK(setae_protocol_is_step_hold_retract(p) == 1);
  CHECK(setae_protocol_nknots(p) == 2);
  CHECK_CLOSE(setae_protocol_knot_values(p)[0], 0.3, 0);
  CHECK_CLOSE(setae_protocol_knot_values(p)[1], 0.3, 0);
  CHECK_CLOSE(setae_protocol_t_unload(p), 2, 0);
  CHECK_CLOSE(setae_protocol_retract_speed(p), 0.05, 0);
  CHECK(setae_scene_adhesion(s) == SETAE_ADHESION_SLP);
  CHECK_CLOSE(setae_scene_dl_max(s), 0.01, 0);
  CHECK_CLOSE(setae_scene_R(s), 20, 0);
  setae_scene_free(&s);

  /* the base scene with a square-lattice geometry and an explicit lambda_s */
  char *text = patched(7, 8, "type = fibrillar\nE_inf = 3\nnu = 0\nb = 0.5\nl = 2\n"
                             "spacing = 1.25\nlattice = square\nlambda_s = 0.75");
  rc = text ? load_text(text, &s, err, sizeof err) : -100;
  if (rc) fprintf(stderr, "square lattice: %s\n", err);
  CHECK(rc == SETAE_OK && s);
  if (s && setae_scene_fibrillar(s, &d) == SETAE_OK) {
    const double lf = pi * 0.25 / 2, c = 1 / lf + 1 / 0.75, ae = 1.25 * 1.25;
    CHECK_CLOSE(d.lambda_f, lf, 1e-14);
    CHECK_CLOSE(d.lambda_s, 0.75, 0);
    CHECK_CLOSE(d.c0, c, 1e-14);
    CHECK_CLOSE(d.A_e, 1.5625, 1e-15);
    CHECK_CLOSE(d.c0bar, c * ae, 1e-14);
    CHECK_CLOSE(d.k_inf, 3 / (c * ae), 1e-14);
    CHECK_CLOSE(setae_scene_k_inf(s), 3 / (c * ae), 1e-14);
    CHECK(setae_protocol_control(setae_scene_protocol(s)) == SETAE_CONTROL_DISPLACEMENT);
  } else {
    CHECK(s != NULL && setae_scene_foundation(s) == SETAE_FOUNDATION_FIBRILLAR);
  }
  setae_scene_free(&s);
  free(text);
}

/* c0bar file: E_inf and c0bar only; a force table that loads and unloads with law = none. */
static void test_fibrillar_c0bar_file(void) {
  char path[1024], err[512];
  setae_scene *s = NULL;
  input_path(path, sizeof path, "scene_fibrillar_c0bar.ini");
  int rc = setae_scene_load(path, &s, err, sizeof err);
  if (rc != SETAE_OK) fprintf(stderr, "%s\n", err);
  CHECK(rc == SETAE_OK);
  if (!s) return;
  CHECK(setae_scene_foundation(s) == SETAE_FOUNDATION_FIBRILLAR);
  setae_fibrillar_derived d;
  CHECK(setae_scene_fibrillar(s, &d) == SETAE_OK);
  CHECK_CLOSE(d.c0bar, 8, 0);
  CHECK_CLOSE(d.E_inf, 12, 0);
  CHECK_CLOSE(d.k_inf, 1.5, 1e-15);
  CHECK(d.from_geometry == 0);
  CHECK_CLOSE(setae_scene_k_inf(s), 1.5, 1e-15);
  const setae_protocol *p = setae_scene_protocol(s);
  CHECK(setae_protocol_control(p) == SETAE_CONTROL_FORCE);
  CHECK(setae_protocol_is_step_hold_retract(p) == 0);
  CHECK(setae_protocol_nknots(p) == 4);
  if (setae_protocol_nknots(p) == 4) {
    const double t[] = {0, 1, 2, 3}, q[] = {0, 0.5, 0.5, 0};
    for (size_t i = 0; i < 4; i++) {
      CHECK_CLOSE(setae_protocol_knot_times(p)[i], t[i], 0);
      CHECK_CLOSE(setae_protocol_knot_values(p)[i], q[i], 0);
    }
  }
  CHECK_CLOSE(setae_protocol_t_final(p), 3, 0);
  CHECK(setae_scene_adhesion(s) == SETAE_ADHESION_NONE);
  CHECK(setae_scene_output_n(s) == 31);
  setae_scene_free(&s);
}

/* The critical-pressure law (law = pc) on a Winkler foundation. */
static void test_pc_file(void) {
  char path[1024], err[512];
  setae_scene *s = NULL;
  input_path(path, sizeof path, "scene_pc.ini");
  int rc = setae_scene_load(path, &s, err, sizeof err);
  if (rc != SETAE_OK) fprintf(stderr, "%s\n", err);
  CHECK(rc == SETAE_OK);
  if (!s) return;
  CHECK(setae_scene_foundation(s) == SETAE_FOUNDATION_WINKLER);
  CHECK_CLOSE(setae_scene_k_inf(s), 3.5, 0);
  CHECK(setae_scene_adhesion(s) == SETAE_ADHESION_PC);
  CHECK_CLOSE(setae_scene_p_c(s), 0.2, 0);
  CHECK(isnan(setae_scene_dl_max(s)));
  CHECK(setae_scene_output_n(s) == 51);
  setae_scene_free(&s);
}

/* Schapery given by p_c, on a Winkler foundation. */
static void test_schapery_pc_file(void) {
  char path[1024], err[512];
  setae_scene *s = NULL;
  input_path(path, sizeof path, "scene_schapery_pc.ini");
  int rc = setae_scene_load(path, &s, err, sizeof err);
  if (rc != SETAE_OK) fprintf(stderr, "%s\n", err);
  CHECK(rc == SETAE_OK);
  if (!s) return;
  CHECK(setae_scene_foundation(s) == SETAE_FOUNDATION_WINKLER);
  CHECK(setae_material_nterms(setae_scene_material(s)) == 2);
  CHECK(setae_scene_adhesion(s) == SETAE_ADHESION_SCHAPERY);
  CHECK_CLOSE(setae_scene_p_c(s), 0.15, 0);
  CHECK(isnan(setae_scene_dl_max(s)));
  CHECK_CLOSE(setae_scene_t_stop(s), 50, 0);
  setae_scene_free(&s);
}

/* Schapery given by Gc, b and chi on a fibrillar surface: p_c = sqrt(b E_inf Gc / chi). */
static void test_schapery_gc_file(void) {
  char path[1024], err[512];
  setae_scene *s = NULL;
  input_path(path, sizeof path, "scene_schapery_gc.ini");
  int rc = setae_scene_load(path, &s, err, sizeof err);
  if (rc != SETAE_OK) fprintf(stderr, "%s\n", err);
  CHECK(rc == SETAE_OK);
  if (!s) return;
  CHECK(setae_scene_foundation(s) == SETAE_FOUNDATION_FIBRILLAR);
  setae_fibrillar_derived d;
  CHECK(setae_scene_fibrillar(s, &d) == SETAE_OK);
  CHECK_CLOSE(d.E_inf, 2.5, 0);
  CHECK(setae_scene_adhesion(s) == SETAE_ADHESION_SCHAPERY);
  /* E_inf = 2.5, Gc = 0.04, b = 0.5, chi = 2.5 [length^2], by hand: */
  const double p_c = sqrt(0.5 * 2.5 * 0.04 / 2.5); /* = sqrt(0.02) */
  CHECK_CLOSE(setae_scene_p_c(s), p_c, 1e-15);
  CHECK_CLOSE(setae_scene_p_c(s), sqrt(0.02), 1e-15);
  CHECK(isnan(setae_scene_dl_max(s)));
  setae_scene_free(&s);

  /* E_inf and c0bar instead of the geometry; the adhesion keys in any order */
  char *text = patched(7, 19, "type = fibrillar\nE_inf = 12\nc0bar = 8\n" MID
                              "\nlaw = schapery\nchi = 3\nGc = 0.5\nb = 2");
  rc = text ? load_text(text, &s, err, sizeof err) : -100;
  if (rc) fprintf(stderr, "schapery Gc with c0bar: %s\n", err);
  CHECK(rc == SETAE_OK && s);
  if (s) {
    CHECK(setae_scene_adhesion(s) == SETAE_ADHESION_SCHAPERY);
    CHECK_CLOSE(setae_scene_p_c(s), 2, 1e-15); /* sqrt(2 * 12 * 0.5 / 3) */
  }
  setae_scene_free(&s);
  free(text);

  /* a force table that only loads may be combined with law = pc and schapery */
  text = patched(13, 19, "type = table\ncontrol = force\npoints = 0:0, 1:0.5\n[adhesion]\n"
                         "law = schapery\np_c = 0.3");
  rc = text ? load_text(text, &s, err, sizeof err) : -100;
  if (rc) fprintf(stderr, "loading force table, schapery: %s\n", err);
  CHECK(rc == SETAE_OK && s);
  if (s) CHECK_CLOSE(setae_scene_p_c(s), 0.3, 0);
  setae_scene_free(&s);
  free(text);
}

/* The base scene itself loads; so do CRLF line ends, a BOM, tabs and '#' inline comments. */
static void test_variants_of_base(void) {
  char err[512];
  setae_scene *s = NULL;
  char *text = patched(BASE_N + 1, BASE_N, NULL);
  CHECK(text && load_text(text, &s, err, sizeof err) == SETAE_OK && s);
  setae_scene_free(&s);
  free(text);

  /* CRLF and a UTF-8 byte-order mark */
  size_t len = 4;
  for (int i = 0; i < BASE_N; i++) len += strlen(base_lines[i]) + 2;
  char *crlf = malloc(len);
  CHECK(crlf != NULL);
  if (crlf) {
    strcpy(crlf, "\xEF\xBB\xBF");
    for (int i = 0; i < BASE_N; i++) {
      strcat(crlf, base_lines[i]);
      strcat(crlf, "\r\n");
    }
    int rc = load_text(crlf, &s, err, sizeof err);
    if (rc) fprintf(stderr, "CRLF: %s\n", err);
    CHECK(rc == SETAE_OK);
    setae_scene_free(&s);
    free(crlf);
  }

  text = patched(4, 4, "rho\t=\t0.75   # a comment");
  CHECK(text && load_text(text, &s, err, sizeof err) == SETAE_OK && s);
  if (s) CHECK_CLOSE(setae_material_rho(setae_scene_material(s)), 0.75, 1e-15);
  setae_scene_free(&s);
  free(text);

  /* what only setae_scene_check can tell is reported at the point it blames (test_scene_lines) */
  text = patched(13, 16, "type = table\npoints = 0:0, 1:0.1, 2:0, 3:0.1");
  CHECK(text && load_text(text, &s, err, sizeof err) == SETAE_ERR_UNSUPPORTED && !s);
  CHECK(strstr(err, ":14: [protocol] points: ") != NULL);
  free(text);

  /* a displacement table that starts below the surface is still reported by the check */
  text = patched(13, 16, "type = table\npoints = 0:-0.1, 1:0.1, 2:0");
  CHECK(text && load_text(text, &s, err, sizeof err) == SETAE_ERR_INVALID && !s);
  CHECK(strstr(err, ":14: [protocol] points: ") != NULL);
  free(text);

  /* a force table that only loads may be combined with law = slp */
  text = patched(13, 16, "type = table\ncontrol = force\npoints = 0:0, 1:0.5, 2:0.5");
  int rc = text ? load_text(text, &s, err, sizeof err) : -100;
  if (rc) fprintf(stderr, "loading force table: %s\n", err);
  CHECK(rc == SETAE_OK && s);
  if (s) {
    CHECK(setae_protocol_control(setae_scene_protocol(s)) == SETAE_CONTROL_FORCE);
    CHECK(setae_scene_adhesion(s) == SETAE_ADHESION_SLP);
  }
  setae_scene_free(&s);
  free(text);

  /* an unloading force table with law = none; the law rejected by the check with slp */
  text = patched(13, 19, "type = table\ncontrol = force\npoints = 0:0, 1:0.5, 2:0\n"
                         "[adhesion]\nlaw = none");
  rc = text ? load_text(text, &s, err, sizeof err) : -100;
  if (rc) fprintf(stderr, "unloading force table, law = none: %s\n", err);
  CHECK(rc == SETAE_OK && s);
  setae_scene_free(&s);
  free(text);
}

static void test_io_errors(void) {
  char path[1024], err[512];
  setae_scene *s = NULL;
  input_path(path, sizeof path, "no_such_scene_file.ini");
  int rc = setae_scene_load(path, &s, err, sizeof err);
  CHECK(rc == SETAE_ERR_IO);
  CHECK(s == NULL);
  CHECK(strstr(err, path) == err);
  CHECK(strstr(err, ": cannot open: ") != NULL);
  CHECK(strstr(err, "No such file") != NULL);
  CHECK(strchr(err, '\n') == NULL);

  input_path(path, sizeof path, ""); /* a directory: opens, but cannot be read */
  rc = setae_scene_load(path, &s, err, sizeof err);
  CHECK(rc == SETAE_ERR_IO);
  CHECK(s == NULL);
  CHECK(strstr(err, path) != NULL);

  /* an empty file: every required section is missing */
  rc = load_text("", &s, err, sizeof err);
  CHECK(rc == SETAE_ERR_PARSE);
  CHECK(strstr(err, ":1: [material]: missing required section") != NULL);

  /* NULL arguments and tiny or absent message buffers */
  CHECK(setae_scene_load(NULL, &s, err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(setae_scene_load(path, NULL, err, sizeof err) == SETAE_ERR_INVALID);
  rc = load_text("[material]\nmodel = x\n", &s, NULL, 0);
  CHECK(rc == SETAE_ERR_PARSE && s == NULL);
  char tiny[8];
  rc = load_text("[material]\nmodel = x\n", &s, tiny, sizeof tiny);
  CHECK(rc == SETAE_ERR_PARSE && strlen(tiny) == sizeof tiny - 1);
}

/* A line longer than inih's buffer is an error at that line, not a silent split. */
static void test_long_line(void) {
  char err[512];
  setae_scene *s = NULL;
  char comment[260], longkey[300];
  memset(comment, 'c', sizeof comment - 1);
  comment[0] = '#';
  comment[sizeof comment - 1] = '\0';
  char *text = patched(3, 3, comment); /* even a comment may not be too long */
  CHECK(text != NULL);
  int rc = text ? load_text(text, &s, err, sizeof err) : -100;
  CHECK(rc == SETAE_ERR_PARSE && s == NULL);
  CHECK(strstr(err, ":3: line too long") != NULL);
  free(text);

  /* 199 characters is the longest line that fits (inih's buffer is 200 bytes) */
  snprintf(longkey, sizeof longkey, "rho = %0193.2f", 0.5);
  CHECK(strlen(longkey) == 199);
  text = patched(4, 4, longkey);
  rc = text ? load_text(text, &s, err, sizeof err) : -100;
  if (rc) fprintf(stderr, "199 chars: %s\n", err);
  CHECK(rc == SETAE_OK);
  setae_scene_free(&s);
  free(text);
  snprintf(longkey, sizeof longkey, "rho = %0194.2f", 0.5);
  text = patched(4, 4, longkey);
  rc = text ? load_text(text, &s, err, sizeof err) : -100;
  CHECK(rc == SETAE_ERR_PARSE && strstr(err, ":4: line too long") != NULL);
  free(text);
}

int main(void) {
  test_standard_solid_file();
  test_prony_file();
  test_table_file();
  test_fibrillar_file();
  test_fibrillar_c0bar_file();
  test_pc_file();
  test_schapery_pc_file();
  test_schapery_gc_file();
  test_variants_of_base();
  test_io_errors();
  test_long_line();
  for (size_t i = 0; i < sizeof bad_cases / sizeof bad_cases[0]; i++)
    run_bad(&bad_cases[i], (int)i);
  CHECK_DONE();
}
