/* test_summary_json.c: the summary as JSON (setae/io.h): the exact text of every kind of value,
 * numbers that read back (strtod, not cJSON) as the same double, null for every non-finite
 * value, strings escaped as on the key = value line, the summaries of a homogenized and a
 * discrete run key by key, and every allocation made to fail (SETAE_ERR_NOMEM, no output, no
 * leak under ASan). Usage: test_summary_json MODELS_DIR. */
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "setae/discrete.h"
#include "setae/error.h"
#include "setae/io.h"
#include "setae/scene.h"
#include "setae/solver.h"
#include "util/fault.h"

/* The token after "KEY": in the JSON text (keys here have no quote or backslash), or NULL. */
static const char *value_of(const char *json, const char *key) {
  char pat[128];
  snprintf(pat, sizeof pat, "\"%s\":", key);
  const char *p = strstr(json, pat);
  return p ? p + strlen(pat) : NULL;
}

/* The length of the number token at p ([-+.0-9eE]). */
static size_t number_len(const char *p) { return strspn(p, "-+.0123456789eE"); }

/* a number key: a token with a fraction or an exponent that strtod reads back as v exactly (the
 * sign of zero too), or null for a value that is not finite */
static void check_number(const char *json, const char *key, double v) {
  const char *p = value_of(json, key);
  CHECK(p != NULL);
  if (!p) return;
  if (!isfinite(v)) {
    CHECK(!strncmp(p, "null", 4) && (p[4] == ',' || p[4] == '}'));
    return;
  }
  size_t n = number_len(p);
  char tok[64] = "";
  if (n < sizeof tok) memcpy(tok, p, n), tok[n] = '\0';
  char *end = NULL;
  double got = strtod(tok, &end);
  if (!(n > 0 && n < sizeof tok && *end == '\0' && got == v && signbit(got) == signbit(v) &&
        strpbrk(tok, ".eE") && (p[n] == ',' || p[n] == '}'))) {
    fprintf(stderr, "%s: '%.*s' does not read back as %.17g\n", key, (int)n, p, v);
    check_failures++;
  }
}

/* an integer key: digits (and a sign) only, exactly v */
static void check_integer(const char *json, const char *key, long v) {
  const char *p = value_of(json, key);
  CHECK(p != NULL);
  if (!p) return;
  char want[32];
  snprintf(want, sizeof want, "%ld", v);
  size_t n = strlen(want);
  CHECK(!strncmp(p, want, n) && (p[n] == ',' || p[n] == '}'));
}

/* A visitor that checks every key of a real summary against the JSON text. */
typedef struct {
  const char *json;
  int keys;
  const char *last; /* the JSON position of the key before: keys must come in order */
} crosscheck;

static void in_order(crosscheck *c, const char *key) {
  char pat[128];
  snprintf(pat, sizeof pat, "\"%s\":", key);
  const char *p = strstr(c->json, pat);
  CHECK(p != NULL && p > c->last);
  if (p) c->last = p;
  c->keys++;
}
static void cc_number(void *ctx, const char *key, double v) {
  in_order(ctx, key);
  check_number(((crosscheck *)ctx)->json, key, v);
}
static void cc_integer(void *ctx, const char *key, long v) {
  in_order(ctx, key);
  check_integer(((crosscheck *)ctx)->json, key, v);
}
static void cc_text(void *ctx, const char *key, const char *v) {
  in_order(ctx, key);
  char want[1200];
  snprintf(want, sizeof want, "\"%s\"", v); /* the summaries' texts need no escape */
  const char *p = value_of(((crosscheck *)ctx)->json, key);
  CHECK(p && !strncmp(p, want, strlen(want)));
}

/* Counts the members of a flat object: the commas outside strings, plus one. */
static int members(const char *json) {
  int n = 1, in_str = 0;
  for (const char *p = json; *p; p++) {
    if (in_str && *p == '\\')
      p++;
    else if (*p == '"')
      in_str = !in_str;
    else if (!in_str && *p == ',')
      n++;
  }
  return n;
}

static void every_kind_of_value_should_print_exactly(void) {
  setae_json *j = NULL;
  CHECK(setae_json_create(&j) == SETAE_OK);
  setae_summary_visitor v = setae_json_visitor(j);
  v.number(v.ctx, "tenth", 0.1);
  v.number(v.ctx, "two", 2.0);
  v.number(v.ctx, "negzero", -0.0);
  v.number(v.ctx, "big", 1e16);
  v.number(v.ctx, "nan", NAN);
  v.number(v.ctx, "inf", INFINITY);
  v.number(v.ctx, "minf", -INFINITY);
  v.integer(v.ctx, "lmax", LONG_MAX);
  v.integer(v.ctx, "lmin", LONG_MIN);
  v.text(v.ctx, "quote", "a\"b\\c/d");
  v.text(v.ctx, "ctl", "x\ny\x1b[31m");
  v.text(v.ctx, "bad_utf8", "\xff\xfe");
  v.text(v.ctx, "utf8", "\xc2\xb5m"); /* micro sign: valid UTF-8, kept */
  v.text(v.ctx, "null", NULL);
  char *out = NULL;
  CHECK(setae_json_print(j, &out) == SETAE_OK && out);
  char want[512];
  snprintf(want, sizeof want,
           "{\"tenth\":0.1,\"two\":2.0,\"negzero\":-0.0,\"big\":1e+16,\"nan\":null,\"inf\":null,"
           "\"minf\":null,\"lmax\":%ld,\"lmin\":%ld,\"quote\":\"a\\\"b\\\\c/d\","
           "\"ctl\":\"x\\\\ny\\\\x1b[31m\",\"bad_utf8\":\"\\\\xff\\\\xfe\",\"utf8\":\"\xc2\xb5m\","
           "\"null\":\"(null)\"}",
           LONG_MAX, LONG_MIN);
  if (out && strcmp(out, want)) {
    fprintf(stderr, "got  %s\nwant %s\n", out, want);
    check_failures++;
  }
  free(out);
  setae_json_free(&j);
  CHECK(j == NULL);
  setae_json_free(&j); /* NULL accepted */
  setae_json_free(NULL);
}

/* Doubles whose shortest form needs 15, 16 and 17 digits, the extremes, subnormals. */
static void numbers_should_read_back_exactly(void) {
  static const double vals[] = {1.0 / 3,      2.0 / 3,  0.1 + 0.2,   1e-300,  5e-324,
                                2.2250738585072014e-308, DBL_MAX, -DBL_MAX, 123456789.125,
                                9007199254740993.0,      -1e-7,   6.02214076e23};
  size_t n = sizeof vals / sizeof vals[0];
  setae_json *j = NULL;
  CHECK(setae_json_create(&j) == SETAE_OK);
  setae_summary_visitor v = setae_json_visitor(j);
  char key[16];
  for (size_t k = 0; k < n; k++) {
    snprintf(key, sizeof key, "v%zu", k);
    v.number(v.ctx, key, vals[k]);
  }
  /* a pseudo-random sweep of bit patterns (every finite double is a possible value) */
  unsigned long long x = 0x9e3779b97f4a7c15ULL;
  double rnd[200];
  for (size_t k = 0; k < 200; k++) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    double d;
    memcpy(&d, &x, sizeof d);
    rnd[k] = isfinite(d) ? d : (double)k;
    snprintf(key, sizeof key, "r%zu", k);
    v.number(v.ctx, key, rnd[k]);
  }
  char *out = NULL;
  CHECK(setae_json_print(j, &out) == SETAE_OK && out);
  if (out) {
    for (size_t k = 0; k < n; k++) {
      snprintf(key, sizeof key, "v%zu", k);
      check_number(out, key, vals[k]);
    }
    for (size_t k = 0; k < 200; k++) {
      snprintf(key, sizeof key, "r%zu", k);
      check_number(out, key, rnd[k]);
    }
    CHECK(members(out) == (int)n + 200);
    CHECK(!strchr(out, '\n'));
  }
  free(out);
  setae_json_free(&j);
}

static setae_scene *load(const char *dir, const char *name) {
  char path[4096], err[1024];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  setae_scene *sc = NULL;
  if (setae_scene_load(path, &sc, err, sizeof err) != SETAE_OK) {
    fprintf(stderr, "%s\n", err);
    check_failures++;
  }
  return sc;
}

/* The JSON of real runs: each key of the visitor, in order, with its exact value; nothing else. */
static void summaries_should_match_the_visitor(const char *dir) {
  setae_scene *sc = load(dir, "winkler_slp.ini");
  setae_solver *s = NULL;
  char *out = NULL;
  CHECK(sc && setae_solver_create(sc, &s) == SETAE_OK);
  CHECK(s && setae_summary_json(sc, s, &out) == SETAE_ERR_STATE && !out); /* not run yet */
  CHECK(s && setae_solver_run(s) == SETAE_OK);
  CHECK(s && setae_summary_json(sc, s, &out) == SETAE_OK && out);
  if (out) {
    crosscheck c = {out, 0, out};
    setae_summary_visitor v = {cc_number, cc_integer, cc_text, &c};
    setae_summary_visit(sc, s, &v);
    CHECK(c.keys > 40 && members(out) == c.keys);
    check_number(out, "Q_pulloff", setae_solver_summary(s)->Q_pulloff);
    check_number(out, "p_c", NAN); /* SLP: p_c does not apply */
  }
  free(out);
  out = NULL;
  CHECK(setae_summary_json(NULL, s, &out) == SETAE_ERR_INVALID && !out);
  CHECK(setae_summary_json(sc, s, NULL) == SETAE_ERR_INVALID);

  /* every allocation of the JSON made to fail: NOMEM and no text, or (past the last) success */
  long hits;
  setae_fault_reset();
  CHECK(setae_summary_json(sc, s, &out) == SETAE_OK);
  free(out);
  out = NULL;
  hits = setae_fault_count(SETAE_FAULT_ALLOC);
  CHECK(hits > 40);
  for (long k = 0; k < hits; k++) {
    setae_fault_reset();
    setae_fault_arm(SETAE_FAULT_ALLOC, k);
    int st = setae_summary_json(sc, s, &out);
    CHECK(st == SETAE_ERR_NOMEM && out == NULL);
    free(out);
    out = NULL;
  }
  setae_fault_reset();
  setae_solver_free(&s);
  setae_scene_free(&sc);

  sc = load(dir, "discrete_flat_layer.ini");
  setae_discrete *d = NULL;
  char err[1024];
  CHECK(sc && setae_discrete_create(sc, &d, err, sizeof err) == SETAE_OK);
  CHECK(d && setae_discrete_summary_json(sc, d, &out) == SETAE_ERR_STATE && !out);
  CHECK(d && setae_discrete_run(d) == SETAE_OK);
  CHECK(d && setae_discrete_summary_json(sc, d, &out) == SETAE_OK && out);
  if (out) {
    crosscheck c = {out, 0, out};
    setae_summary_visitor v = {cc_number, cc_integer, cc_text, &c};
    setae_discrete_summary_visit(sc, d, &v);
    CHECK(c.keys > 40 && members(out) == c.keys);
    check_number(out, "Q_m", setae_discrete_get_summary(d)->Q_m);
  }
  free(out);
  setae_discrete_free(&d);
  setae_scene_free(&sc);
}

/* issue 21: a key given twice (two warnings, one fitted_scene per scene) becomes one array of its
 * values in order, at the place of the first: a JSON object never holds a key twice (most
 * readers would keep only the last) */
static void repeated_keys_should_become_arrays(void) {
  setae_json *j = NULL;
  char *out = NULL;
  if (setae_json_create(&j) != SETAE_OK) {
    check_failures++;
    return;
  }
  setae_summary_visitor v = setae_json_visitor(j);
  v.text(v.ctx, "a", "x");
  v.text(v.ctx, "warning", "first");
  v.number(v.ctx, "b", 1.5);
  v.text(v.ctx, "warning", "second");
  v.text(v.ctx, "warning", "third");
  v.integer(v.ctx, "c", 3);
  if (setae_json_print(j, &out) != SETAE_OK || !out ||
      strcmp(out, "{\"a\":\"x\",\"warning\":[\"first\",\"second\",\"third\"],\"b\":1.5,\"c\":3}")) {
    fprintf(stderr, "repeated keys: got %s\n", out ? out : "(null)");
    check_failures++;
  }
  free(out);
  setae_json_free(&j);
}

int main(int argc, char **argv) {
  repeated_keys_should_become_arrays();
  every_kind_of_value_should_print_exactly();
  numbers_should_read_back_exactly();
  summaries_should_match_the_visitor(argc > 1 ? argv[1] : "models");
  CHECK_DONE();
}
