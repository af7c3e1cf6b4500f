/* test_validation_scene_comments.c: every formula or derived value that a shipped scene's comment
 * states (every .ini of models/, models/materials/ and validation/scenes/) is recomputed here from
 * the file's own keys and compared with the number the comment gives (issue 9, item 18).
 *
 * The files are read with a tiny INI reader of this test (sections, key = value, indented
 * continuation lines of lists, '#'/';' comments), independent of the library's loader. Each
 * comment is joined into one line and searched for the claims this test knows (table `claims`).
 * Every claim found is checked and blanked out; an '=' left over in a comment is a formula that
 * nobody checks, and fails the test: a new scene must either state only what is checked here
 * (add a claim) or state no formula. A claim that needs the model (the jump a(0+), Q(t) on a
 * step, a^2 = 2 R delta0 on loading) is checked against a run of the library on that scene, with
 * the expected value from the comment's closed form and constants recomputed here (the pillar
 * formulas of eqs. 11, 12, 19, 23, restated in setae/scene.h).
 *
 * The test can fail: `self_test` feeds the checkers an in-memory copy of the Schapery scene with
 * the erroneous chi = A_e^2/(4 pi b^2) (the value shipped before this test), one with eps1 off by
 * one digit and one with an unknown formula, and requires each to be flagged. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_math.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "setae/error.h"
#include "setae/io.h"
#include "setae/scene.h"
#include "setae/solver.h"

/* ---- the reader ---------------------------------------------------------------------------- */

enum { MAXKV = 64, VLEN = 2048, CLEN = 8192 };
typedef struct {
  char sec[32], key[32], val[VLEN];
} kv_t;
typedef struct {
  const char *path; /* the scene's path, NULL for an in-memory text (no runs) */
  kv_t kv[MAXKV];
  int nkv;
  char comment[CLEN]; /* all comment lines, '#' stripped, joined by blanks */
} ini_t;

static void trim(char *s) {
  size_t n = strlen(s);
  while (n && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\r')) s[--n] = 0;
  size_t k = strspn(s, " \t");
  memmove(s, s + k, strlen(s + k) + 1);
}

/* Parses text into *ini; 0 on success. */
static int ini_parse(const char *text, ini_t *ini) {
  char sec[32] = "";
  const char *p = text;
  ini->nkv = 0;
  ini->comment[0] = 0;
  while (*p) {
    const char *e = strchr(p, '\n');
    size_t len = e ? (size_t)(e - p) : strlen(p);
    char line[VLEN];
    if (len >= sizeof line) return -1;
    memcpy(line, p, len);
    line[len] = 0;
    p += len + (e ? 1 : 0);
    const int indented = line[0] == ' ' || line[0] == '\t';
    trim(line);
    if (!line[0]) continue;
    if (line[0] == '#' || line[0] == ';') {
      char *body = line + 1;
      trim(body);
      if (strlen(ini->comment) + strlen(body) + 2 >= CLEN) return -1;
      strcat(ini->comment, body);
      strcat(ini->comment, " ");
    } else if (line[0] == '[') {
      char *q = strchr(line, ']');
      if (!q || (size_t)(q - line) > sizeof sec) return -1;
      *q = 0;
      snprintf(sec, sizeof sec, "%.31s", line + 1);
    } else if (indented && ini->nkv > 0) { /* continuation of a list */
      kv_t *k = &ini->kv[ini->nkv - 1];
      if (strlen(k->val) + strlen(line) + 2 >= VLEN) return -1;
      strcat(k->val, " ");
      strcat(k->val, line);
    } else {
      char *q = strchr(line, '=');
      if (!q || ini->nkv == MAXKV) return -1;
      *q = 0;
      kv_t *k = &ini->kv[ini->nkv++];
      snprintf(k->sec, sizeof k->sec, "%.31s", sec);
      snprintf(k->key, sizeof k->key, "%.31s", line);
      trim(k->key);
      snprintf(k->val, sizeof k->val, "%.2047s", q + 1);
      trim(k->val);
    }
  }
  return 0;
}

static const char *ini_get(const ini_t *ini, const char *sec, const char *key) {
  for (int i = 0; i < ini->nkv; i++)
    if (!strcmp(ini->kv[i].sec, sec) && !strcmp(ini->kv[i].key, key)) return ini->kv[i].val;
  return NULL;
}

/* a numeric key; NaN if missing or not one number */
static double num(const ini_t *ini, const char *sec, const char *key) {
  const char *v = ini_get(ini, sec, key);
  if (!v) return NAN;
  char *end;
  double x = strtod(v, &end);
  while (*end == ' ') end++;
  return *end ? NAN : x;
}

/* a comma-separated list; returns the count (-1 on a malformed entry) */
static int numlist(const ini_t *ini, const char *sec, const char *key, double *x, int max) {
  const char *v = ini_get(ini, sec, key);
  if (!v) return 0;
  int n = 0;
  for (;;) {
    char *end;
    double d = strtod(v, &end);
    if (end == v || n == max) return -1;
    x[n++] = d;
    while (*end == ' ') end++;
    if (!*end) return n;
    if (*end != ',') return -1;
    v = end + 1;
  }
}

static int is(const ini_t *ini, const char *sec, const char *key, const char *want) {
  const char *v = ini_get(ini, sec, key);
  return v && !strcmp(v, want);
}

/* ---- constants recomputed from the keys ---------------------------------------------------- */

/* rho and tau_R of the material: standard solid as given, Prony rho = 1/(1 + sum g) */
static double mat_rho(const ini_t *ini) {
  if (is(ini, "material", "model", "standard-solid")) return num(ini, "material", "rho");
  double g[64];
  int n = numlist(ini, "material", "g", g, 64);
  if (n <= 0) return NAN;
  double s = 0;
  for (int i = 0; i < n; i++) s += g[i];
  return 1 / (1 + s);
}

/* the cell area of the lattice, A_e = spacing^2 (square) or (sqrt 3/2) spacing^2 (hexagonal) */
static double cell_area(const ini_t *ini) {
  const double s = num(ini, "foundation", "spacing");
  if (is(ini, "foundation", "lattice", "hexagonal")) return sqrt(3.0) / 2 * s * s;
  return is(ini, "foundation", "lattice", "square") ? s * s : NAN;
}

/* c0bar: given, or from the pillar geometry (eqs. 11, 12, 19, 23) */
static double c0bar(const ini_t *ini) {
  const double given = num(ini, "foundation", "c0bar");
  if (!isnan(given)) return given;
  const double b = num(ini, "foundation", "b"), l = num(ini, "foundation", "l");
  const double nu = num(ini, "foundation", "nu");
  const double lf = M_PI * b * b * (1 - nu * nu) / l, ls = 2 * b;
  return (1 / lf + 1 / ls) * cell_area(ini);
}

/* k_inf: the Winkler key, or E_inf/c0bar (eq. 23) */
static double k_inf(const ini_t *ini) {
  if (is(ini, "foundation", "type", "winkler")) return num(ini, "foundation", "k_inf");
  return num(ini, "foundation", "E_inf") / c0bar(ini);
}

/* ---- runs (only for claims about the model) ------------------------------------------------ */

/* runs the scene at its own settings; NULL on failure (reported) */
static setae_solver *run_scene(const ini_t *ini, setae_scene **sc) {
  char err[512];
  *sc = NULL;
  if (!ini->path) return NULL;
  setae_solver *sv = NULL;
  int st = setae_scene_load(ini->path, sc, err, sizeof err);
  if (st) {
    fprintf(stderr, "%s: load failed: %s\n", ini->path, err);
    return NULL;
  }
  st = setae_solver_create(*sc, &sv);
  if (!st) st = setae_solver_run(sv);
  if (st) {
    fprintf(stderr, "%s: run failed: %s\n", ini->path, sv ? setae_solver_message(sv) : "");
    setae_solver_free(&sv);
  }
  return sv;
}

/* ---- the claims ---------------------------------------------------------------------------- */

/* A claim is a literal text in a comment, optionally followed by the number it states (`want`).
 * Its checker returns the relative error of the recomputed value (or 0/1 for a yes/no claim)
 * and a tolerance. The values in the files carry 9-12 significant digits. */
typedef struct {
  const char *text;
  int has_number; /* a number (or a fraction a/b) follows the text */
  double (*got)(const ini_t *ini, double want, double *tol);
} claim_t;

static double rel(double got, double want) { return fabs(got - want) / fabs(want); }

static double c_eps0(const ini_t *ini, double want, double *tol) {
  *tol = 1e-9;
  return rel(num(ini, "protocol", "delta_max") / num(ini, "adhesion", "dl_max"), want);
}
static double c_eps1(const ini_t *ini, double want, double *tol) {
  *tol = 1e-12;
  return rel(num(ini, "protocol", "delta_max") / (num(ini, "protocol", "V") * num(ini, "material", "tau")),
             want);
}
static double c_rho(const ini_t *ini, double want, double *tol) {
  *tol = 1e-5; /* the Prony weights are printed to 6 digits */
  return rel(mat_rho(ini), want);
}
static double c_tau(const ini_t *ini, double want, double *tol) {
  *tol = 1e-15;
  return rel(num(ini, "material", "tau"), want);
}
static double c_tm(const ini_t *ini, double want, double *tol) {
  *tol = 1e-15;
  return rel(num(ini, "protocol", "t_hold") / num(ini, "material", "tau"), want);
}
static double c_V(const ini_t *ini, double want, double *tol) {
  *tol = 1e-15;
  return rel(num(ini, "protocol", "V"), want);
}
static double c_pcbar(const ini_t *ini, double want, double *tol) {
  *tol = 1e-12;
  return rel(num(ini, "adhesion", "p_c") / (k_inf(ini) * num(ini, "protocol", "delta_max")), want);
}
static double c_ratio(const ini_t *ini, double want, double *tol) { /* glassy/rubbery = 1/rho */
  *tol = 1e-5;
  return rel(1 / mat_rho(ini), want);
}
/* chi = A_e^2/(8 pi b^2) [length^2] (eqs. 50-52), with the pillars of [foundation] */
static double c_chi(const ini_t *ini, double want, double *tol) {
  (void)want;
  *tol = 1e-9; /* chi is written with 9 digits */
  const double b = num(ini, "foundation", "b"), Ae = cell_area(ini);
  if (num(ini, "adhesion", "b") != b) return 1; /* "for these pillars" */
  return rel(num(ini, "adhesion", "chi"), Ae * Ae / (8 * M_PI * b * b));
}
/* p_c = sqrt(b E_inf Gc/chi) (eq. 63): the library's p_c of the loaded scene against the keys */
static double c_pc_gc(const ini_t *ini, double want, double *tol) {
  (void)want;
  *tol = 1e-14;
  const double pc = sqrt(num(ini, "adhesion", "b") * num(ini, "foundation", "E_inf") *
                         num(ini, "adhesion", "Gc") / num(ini, "adhesion", "chi"));
  if (!ini->path) return isfinite(pc) ? 0 : 1;
  setae_scene *sc = NULL;
  char err[512];
  if (setae_scene_load(ini->path, &sc, err, sizeof err)) return 1;
  double e = rel(setae_scene_p_c(sc), pc);
  setae_scene_free(&sc);
  return e;
}
/* the law the comment names is the law of [adhesion] */
static double c_law_none(const ini_t *ini, double want, double *tol) {
  (void)want;
  *tol = 0;
  return is(ini, "adhesion", "law", "none") ? 0 : 1;
}
static double c_law_pc(const ini_t *ini, double want, double *tol) {
  (void)want;
  *tol = 0;
  return is(ini, "adhesion", "law", "pc") ? 0 : 1;
}
/* "unloading to Q = 0": a force table that ends at zero force */
static double c_table_to_zero(const ini_t *ini, double want, double *tol) {
  (void)want;
  *tol = 0;
  const char *pts = ini_get(ini, "protocol", "points");
  const char *last = pts ? strrchr(pts, ':') : NULL;
  return is(ini, "protocol", "control", "force") && last && strtod(last + 1, NULL) == 0 ? 0 : 1;
}
/* a(0+) = (4 R c0bar Q0 rho/(pi E_inf))^(1/4) under a force step: the run's a at t = 0 */
static double c_a0_force(const ini_t *ini, double want, double *tol) {
  (void)want;
  *tol = 1e-9;
  const double a0 = pow(4 * num(ini, "punch", "R") * c0bar(ini) * num(ini, "protocol", "Q_max") *
                            mat_rho(ini) / (M_PI * num(ini, "foundation", "E_inf")),
                        0.25);
  setae_scene *sc;
  setae_solver *sv = run_scene(ini, &sc);
  if (!ini->path) return 0;
  double e = 1;
  if (sv && setae_solver_nrows(sv) > 0 && setae_solver_rows(sv)[0].t == 0)
    e = rel(setae_solver_rows(sv)[0].a, a0);
  setae_solver_free(&sv);
  setae_scene_free(&sc);
  return e;
}
/* on a displacement step held to t_hold: a = sqrt(2 R delta00) (eq. 36) and
 * Q(t) = pi R E_inf delta00^2 Psi(t)/c0bar (eq. 35), Psi of the standard solid */
static double step_check(const ini_t *ini, int force) {
  const double R = num(ini, "punch", "R"), d = num(ini, "protocol", "delta_max");
  const double th = num(ini, "protocol", "t_hold"), rho = mat_rho(ini), tau = num(ini, "material", "tau");
  setae_scene *sc;
  setae_solver *sv = run_scene(ini, &sc);
  if (!ini->path) return 0;
  double worst = sv ? 0 : 1;
  int used = 0;
  for (size_t k = 0; sv && k < setae_solver_nrows(sv); k++) {
    const setae_row *r = &setae_solver_rows(sv)[k];
    if (!(r->t > 0 && r->t < th)) continue;
    const double psi = 1 + (1 - rho) / rho * exp(-r->t / tau);
    const double e = force ? rel(r->Q, M_PI * R * num(ini, "foundation", "E_inf") * d * d * psi / c0bar(ini))
                           : rel(r->a, sqrt(2 * R * d));
    if (e > worst) worst = e;
    used++;
  }
  setae_solver_free(&sv);
  setae_scene_free(&sc);
  return used > 10 ? worst : 1;
}
static double c_step_a(const ini_t *ini, double want, double *tol) {
  (void)want;
  *tol = 1e-12;
  return step_check(ini, 0);
}
static double c_step_Q(const ini_t *ini, double want, double *tol) {
  (void)want;
  *tol = 1e-9;
  return step_check(ini, 1);
}
/* a^2 = 2 R delta0 (eq. 29) on every loading row with delta0 > 0 */
static double c_a_loading(const ini_t *ini, double want, double *tol) {
  (void)want;
  *tol = 1e-12;
  const double R = num(ini, "punch", "R");
  setae_scene *sc;
  setae_solver *sv = run_scene(ini, &sc);
  if (!ini->path) return 0;
  double worst = sv ? 0 : 1;
  int used = 0;
  for (size_t k = 0; sv && k < setae_solver_nrows(sv); k++) {
    const setae_row *r = &setae_solver_rows(sv)[k];
    if (r->phase != SETAE_PHASE_LOADING || !(r->delta > 0)) continue;
    const double e = rel(r->a * r->a, 2 * R * r->delta);
    if (e > worst) worst = e;
    used++;
  }
  setae_solver_free(&sv);
  setae_scene_free(&sc);
  return used > 10 ? worst : 1;
}

/* eq. 6 under SLP: a(t) = a_m sqrt(1 - V (t - t_inc)/delta00) on (t_inc, t_end), with the closed
 * forms a_m = sqrt(2 R delta00) and t_inc = t_hold + dl_max/V; max |a - eq. 6|/a_m */
static double c_eq6(const ini_t *ini, double want, double *tol) {
  (void)want;
  *tol = 1e-10; /* 1e-15 measured (closed-form unloading); margin for the solver's tolerance */
  const double R = num(ini, "punch", "R"), d = num(ini, "protocol", "delta_max");
  const double V = num(ini, "protocol", "V");
  const double am = sqrt(2 * R * d), tinc = num(ini, "protocol", "t_hold") + num(ini, "adhesion", "dl_max") / V;
  if (!is(ini, "adhesion", "law", "slp")) return 1;
  setae_scene *sc;
  setae_solver *sv = run_scene(ini, &sc);
  if (!ini->path) return 0;
  double worst = sv ? 0 : 1;
  int used = 0;
  for (size_t k = 0; sv && k < setae_solver_nrows(sv); k++) {
    const setae_row *r = &setae_solver_rows(sv)[k];
    const double x = 1 - V * (r->t - tinc) / d;
    if (!(r->t > tinc && x > 0)) continue;
    worst = fmax(worst, fabs(r->a - am * sqrt(x)) / am);
    used++;
  }
  setae_solver_free(&sv);
  setae_scene_free(&sc);
  return used > 10 ? worst : 1;
}

static const claim_t claims[] = {
    {"a(t) = a_m sqrt(1 - V (t - t_inc)/delta00)", 0, c_eq6},
    {"eps0 = delta00/dl_max =", 1, c_eps0},
    {"eps1 = delta00/(V tau_R) =", 1, c_eps1},
    {"eps1 =", 1, c_eps1},
    {"eps0 =", 1, c_eps0},
    {"rho = k_inf/k_0 =", 1, c_rho},
    {"rho =", 1, c_rho},
    {"tau_R =", 1, c_tau},
    {"t_m =", 1, c_tm}, /* "t_m = 10 tau_R" */
    {"V =", 1, c_V},
    {"pc_bar = p_c/(k_inf delta00) =", 1, c_pcbar},
    {"Glassy/rubbery modulus ratio", 1, c_ratio},
    {"glassy/rubbery ratio", 1, c_ratio},
    {"p_c = sqrt(b E_inf Gc / chi)", 0, c_pc_gc},
    {"chi = A_e^2/(8 pi b^2)", 0, c_chi},
    {"p(a,t) = -p_c", 0, c_law_pc},
    {"p(a,t) = 0", 0, c_law_none},
    {"to Q = 0", 0, c_table_to_zero},
    {"a(0+) = (4 R c0bar Q0 rho / (pi E_inf))^(1/4)", 0, c_a0_force},
    {"a = sqrt(2 R delta00)", 0, c_step_a},
    {"Q(t) = pi R E_inf delta00^2 Psi(t) / c0bar", 0, c_step_Q},
    {"a = sqrt(2 R delta0)", 0, c_a_loading},
    {"a^2 = 2 R delta0", 0, c_a_loading},
};
enum { NCLAIMS = sizeof claims / sizeof claims[0] };

/* Checks every claim in ini's comment and every leftover '='. Returns the number of failures
 * (printed when verbose) and counts the claims checked in *nchecked. */
static int check_comments(const ini_t *ini, const char *name, int verbose, int *nchecked) {
  char c[CLEN];
  snprintf(c, sizeof c, "%s", ini->comment);
  int fails = 0;
  *nchecked = 0;
  for (int k = 0; k < NCLAIMS; k++) { /* longer texts first in the table: they win */
    const size_t L = strlen(claims[k].text);
    for (char *p = strstr(c, claims[k].text); p; p = strstr(p, claims[k].text)) {
      char *q = p + L, *end = q;
      double want = NAN;
      if (claims[k].has_number) {
        want = strtod(q, &end);
        if (end == q) {
          p = q; /* the text without a number: not this claim */
          continue;
        }
        if (*end == '/' && end[1] >= '0' && end[1] <= '9') { /* a fraction, "1/3" */
          char *e2;
          want /= strtod(end + 1, &e2);
          end = e2;
        }
      }
      double tol = 0;
      const double err = claims[k].got(ini, want, &tol);
      (*nchecked)++;
      if (!(err <= tol)) {
        fails++;
        if (verbose)
          fprintf(stderr, "%s: comment claim '%.*s' does not hold: rel. error %.3g > %.3g\n", name,
                  (int)(end - p), p, err, tol);
      } else if (verbose > 1) {
        printf("%s: '%.*s' holds (rel. error %.2g)\n", name, (int)(end - p), p, err);
      }
      memset(p, ' ', (size_t)(end - p));
      p = end;
    }
  }
  for (char *p = strchr(c, '='); p; p = strchr(p + 1, '=')) {
    fails++;
    if (verbose) {
      const char *from = p - c > 30 ? p - 30 : c;
      fprintf(stderr, "%s: comment formula not checked by this test: '...%.60s...'\n", name, from);
    }
  }
  return fails;
}

static char *slurp(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  char *buf = malloc(65536);
  size_t n = buf ? fread(buf, 1, 65535, f) : 0;
  fclose(f);
  if (buf) buf[n] = 0;
  return buf;
}

/* ---- every shipped file -------------------------------------------------------------------- */

static int check_dir(const char *dir, int *nfiles) {
  DIR *d = opendir(dir);
  CHECK(d != NULL);
  if (!d) return 0;
  int total = 0;
  struct dirent *e;
  while ((e = readdir(d))) {
    const size_t n = strlen(e->d_name);
    if (n < 5 || strcmp(e->d_name + n - 4, ".ini")) continue;
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
    char *text = slurp(path);
    CHECK(text != NULL);
    if (!text) continue;
    static ini_t ini;
    CHECK(ini_parse(text, &ini) == 0);
    free(text);
    ini.path = path;
    int nc = 0;
    const int f = check_comments(&ini, e->d_name, 1, &nc);
    CHECK(f == 0);
    printf("%-28s %d comment claim(s) checked, %d failed\n", e->d_name, nc, f);
    total += nc;
    (*nfiles)++;
  }
  closedir(d);
  return total;
}

/* ---- the checks can fail ------------------------------------------------------------------- */

static const char bad_scene[] =
    "# chi = A_e^2/(8 pi b^2) and p_c = sqrt(b E_inf Gc / chi); rho = 0.25, eps1 = 5\n"
    "[material]\nmodel = standard-solid\nrho = 0.25\ntau = 2\n"
    "[foundation]\ntype = fibrillar\nE_inf = 1.0\nnu = 0.5\nb = 0.005\nl = 0.02\n"
    "spacing = 0.02\nlattice = square\n"
    "[protocol]\ntype = step-hold-retract\ndelta_max = 0.02\nt_hold = 20\nV = 0.002\n"
    "[adhesion]\nlaw = schapery\nGc = 4e-5\nb = 0.005\nchi = CHI\n";

static int fails_of(const char *text) {
  static ini_t ini;
  if (ini_parse(text, &ini)) return -1;
  ini.path = NULL;
  int nc;
  return check_comments(&ini, "self-test", 0, &nc);
}

static void self_test(void) {
  char buf[2048];
  const char *at = strstr(bad_scene, "CHI");
  /* the value shipped before: A_e^2/(4 pi b^2) */
  snprintf(buf, sizeof buf, "%.*s0.000509295818%s", (int)(at - bad_scene), bad_scene, at + 3);
  CHECK(fails_of(buf) == 1);
  /* the right one */
  snprintf(buf, sizeof buf, "%.*s0.000254647909%s", (int)(at - bad_scene), bad_scene, at + 3);
  CHECK(fails_of(buf) == 0);
  /* a wrong eps1 */
  char *e = strstr(buf, "eps1 = 5");
  CHECK(e != NULL);
  if (e) e[7] = '6';
  CHECK(fails_of(buf) == 1);
  if (e) e[7] = '5';
  /* a formula nobody checks */
  char buf2[2200];
  snprintf(buf2, sizeof buf2, "# k_inf = E_inf / c0bar\n%s", buf);
  CHECK(fails_of(buf2) == 1);
}

int main(void) {
  gsl_set_error_handler_off();
  self_test();
  /* the models directory, next to this file's directory (CMake compiles with absolute paths) */
  char dir[4096];
  snprintf(dir, sizeof dir, "%s", __FILE__);
  char *slash = strrchr(dir, '/');
  CHECK(slash != NULL);
  if (!slash) CHECK_DONE();
  strcpy(slash, "/../models");
  int nfiles = 0, nclaims = check_dir(dir, &nfiles);
  strcat(dir, "/materials");
  nclaims += check_dir(dir, &nfiles);
  strcpy(slash, "/../validation/scenes");
  nclaims += check_dir(dir, &nfiles);
  printf("%d files, %d claims\n", nfiles, nclaims);
  CHECK(nfiles >= 26); /* 21 scenes, 4 materials, 1 validation scene today: all were found */
  CHECK_DONE();
}
