/* test_sweep.c: setae/sweep.h: the SPEC grammar (good and bad), the grid's order, the Latin
 * hypercube's strata and seed, failed points as rows without numbers, the map file (columns,
 * quoting, the partial marker), the serialized rows, and runs on 1 and 2 threads giving the
 * same bits on ~20 points of five scenes (both engines). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "scratch.h"
#include "setae/error.h"
#include "setae/fit.h"
#include "setae/io.h"
#include "setae/scene.h"
#include "setae/sweep.h"

static const char *models;

static setae_scene *load(const char *name) {
  char path[1024], err[512];
  snprintf(path, sizeof path, "%s/%s", models, name);
  setae_scene *sc = NULL;
  if (setae_scene_load(path, &sc, err, sizeof err) != SETAE_OK) fprintf(stderr, "%s\n", err);
  return sc;
}

static void good_specs_should_parse(void) {
  setae_sweep_spec s;
  char err[256];
  CHECK(setae_sweep_spec_parse("1:2:5", &s, err, sizeof err) == SETAE_OK);
  CHECK(s.kind == SETAE_SWEEP_LINEAR && s.n == 5 && s.a == 1 && s.b == 2);
  CHECK(setae_sweep_spec_value(&s, 0) == 1 && setae_sweep_spec_value(&s, 4) == 2);
  CHECK(setae_sweep_spec_value(&s, 2) == 1.5 && setae_sweep_spec_value(&s, 1) == 1.25);
  CHECK(isnan(setae_sweep_spec_value(&s, 5)));
  setae_sweep_spec_clear(&s);
  CHECK(setae_sweep_spec_parse("3:1:3", &s, err, sizeof err) == SETAE_OK); /* downwards */
  CHECK(setae_sweep_spec_value(&s, 1) == 2);
  setae_sweep_spec_clear(&s);
  CHECK(setae_sweep_spec_parse("7:7:1", &s, err, sizeof err) == SETAE_OK && s.n == 1);
  CHECK(setae_sweep_spec_value(&s, 0) == 7);
  setae_sweep_spec_clear(&s);
  CHECK(setae_sweep_spec_parse("0.001:10:5:log", &s, err, sizeof err) == SETAE_OK);
  CHECK(s.kind == SETAE_SWEEP_LOG && s.n == 5);
  CHECK(setae_sweep_spec_value(&s, 0) == 0.001 && setae_sweep_spec_value(&s, 4) == 10);
  /* geometric: 0.01, 0.1, 1 (within rounding) */
  CHECK_CLOSE(setae_sweep_spec_value(&s, 1), 0.01, 1e-14);
  CHECK_CLOSE(setae_sweep_spec_value(&s, 3), 1, 1e-14);
  setae_sweep_spec_clear(&s);
  CHECK(setae_sweep_spec_parse("0.5,2, 3e-1", &s, err, sizeof err) == SETAE_OK);
  CHECK(s.kind == SETAE_SWEEP_LIST && s.n == 3 && setae_sweep_spec_value(&s, 2) == 0.3);
  setae_sweep_spec_clear(&s);
  CHECK(setae_sweep_spec_parse("42", &s, err, sizeof err) == SETAE_OK && s.n == 1);
  setae_sweep_spec_clear(&s);
}

static void bad_specs_should_say_what_was_expected(void) {
  static const struct {
    const char *spec, *says;
  } bad[] = {{"1:2:0", "n: expected an integer >= 1"},
             {"1:2:-3", "n: expected an integer >= 1"},
             {"1:2:2.5", "n: expected an integer >= 1"},
             {"1:2", "expected a:b:n"},
             {"1:2:3:4:5", "expected a:b:n"},
             {"1:2:3:lin", "expected 'log'"},
             {"2:1:3:log", "a < b"},
             {"1:1:3:log", "a < b"},
             {"0:1:3:log", "positive bounds"},
             {"-1:1:3:log", "positive bounds"},
             {"1:1:3", "a != b"},
             {"x:2:3", "a: expected a finite number"},
             {"1:inf:3", "b: expected a finite number"},
             {"1,,2", "an empty value"},
             {"1,abc", "expected a finite number, got 'abc'"},
             {"", "expected a:b:n"},
             {"nan", "expected a finite number"}};
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
    setae_sweep_spec s;
    char err[256] = "";
    int st = setae_sweep_spec_parse(bad[k].spec, &s, err, sizeof err);
    CHECK(st == SETAE_ERR_INVALID);
    if (!strstr(err, bad[k].says)) {
      fprintf(stderr, "spec '%s': message '%s' lacks '%s'\n", bad[k].spec, err, bad[k].says);
      check_failures++;
    }
    CHECK(!strchr(err, '\n'));
  }
}

static void bad_keys_and_designs_should_be_refused(void) {
  setae_scene *sc = load("winkler_slp.ini");
  CHECK(sc != NULL);
  if (!sc) return;
  setae_sweep *s = NULL;
  char err[512] = "";
  CHECK(setae_sweep_create(sc, &s) == SETAE_OK);
  CHECK(setae_sweep_add_vary(s, "protocol.speed=1:2:3", err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(strstr(err, "protocol.speed") && strstr(err, "unknown key"));
  CHECK(setae_sweep_add_vary(s, "adhesion.p_c=1:2:3", err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(strstr(err, "applies only"));
  CHECK(setae_sweep_add_vary(s, "protocol.V", err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(strstr(err, "expected KEY=SPEC"));
  CHECK(setae_sweep_add_vary(s, "=1:2:3", err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(setae_sweep_add_vary(s, "protocol.V=1:2:0", err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(strstr(err, "protocol.V=1:2:0") && strstr(err, "n: expected"));
  CHECK(setae_sweep_prepare(s, 0, err, sizeof err) == SETAE_ERR_INVALID); /* no key yet */
  CHECK(setae_sweep_add_vary(s, "protocol.V=0.01:0.1:10000", err, sizeof err) == SETAE_OK);
  CHECK(setae_sweep_add_vary(s, "protocol.V=1,2", err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(strstr(err, "twice"));
  CHECK(setae_sweep_add_vary(s, "protocol.t_hold=1:2:1001", err, sizeof err) == SETAE_OK);
  /* 10000 x 1001 > 1e7: refused without force, with the count */
  CHECK(setae_sweep_prepare(s, 0, err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(strstr(err, "10010000 points") && strstr(err, "--force"));
  CHECK(setae_sweep_npoints(s) == 0);
  setae_sweep_free(&s);
  /* a count that overflows size_t is refused even with force */
  CHECK(setae_sweep_create(sc, &s) == SETAE_OK);
  CHECK(setae_sweep_add_vary(s, "protocol.V=1:2:1e15", err, sizeof err) == SETAE_OK);
  CHECK(setae_sweep_add_vary(s, "protocol.t_hold=1:2:1e15", err, sizeof err) == SETAE_OK);
  CHECK(setae_sweep_prepare(s, 1, err, sizeof err) == SETAE_ERR_INVALID); /* even with force */
  CHECK(strstr(err, "too many even so"));
  setae_sweep_free(&s);
  setae_scene_free(&sc);
}

/* The keys a sweep adds to setae_scene_set_param: each reads back, changes what it names and
 * nothing else, and is refused (naming the key) where it does not apply. */
static void new_scene_keys_should_set_what_they_name(void) {
  char err[256];
  double v = 0;
  setae_scene *w = load("winkler_slp.ini"), *f = load("fibrillar_force_slp.ini");
  setae_scene *d = load("discrete_flat_layer.ini");
  CHECK(w && f && d);
  if (!w || !f || !d) goto done;
  CHECK(setae_scene_get_param(w, "protocol.delta_max", &v, err, sizeof err) == SETAE_OK &&
        v == 0.1);
  CHECK(setae_scene_set_param(w, "protocol.delta_max", 0.2, err, sizeof err) == SETAE_OK);
  CHECK(setae_protocol_knot_values(setae_scene_protocol(w))[0] == 0.2);
  CHECK(setae_protocol_retract_speed(setae_scene_protocol(w)) == 0.02);
  CHECK(setae_scene_get_param(w, "protocol.t_hold", &v, err, sizeof err) == SETAE_OK && v == 10);
  CHECK(setae_scene_get_param(w, "protocol.Q_max", &v, err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(strstr(err, "protocol.Q_max") == err && strstr(err, "force control"));
  CHECK(setae_scene_get_param(f, "protocol.Q_max", &v, err, sizeof err) == SETAE_OK && v == 0.01);
  CHECK(setae_scene_set_param(f, "protocol.Q_max", 0.02, err, sizeof err) == SETAE_OK);
  CHECK(setae_protocol_control(setae_scene_protocol(f)) == SETAE_CONTROL_FORCE);
  CHECK(setae_protocol_knot_values(setae_scene_protocol(f))[0] == 0.02);
  CHECK(setae_scene_get_param(f, "protocol.delta_max", &v, err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(setae_scene_get_param(w, "adhesion.P_c", &v, err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(setae_scene_get_param(w, "foundation.spacing", &v, err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(strstr(err, "discrete"));
  CHECK(setae_scene_get_param(d, "adhesion.P_c", &v, err, sizeof err) == SETAE_OK && v == 0.5);
  CHECK(setae_scene_set_param(d, "adhesion.P_c", 0.7, err, sizeof err) == SETAE_OK);
  CHECK(setae_scene_P_c(d) == 0.7 && setae_scene_adhesion(d) == SETAE_ADHESION_PC);
  setae_discrete_array da;
  CHECK(setae_scene_set_param(d, "foundation.spacing", 5, err, sizeof err) == SETAE_OK);
  CHECK(setae_scene_discrete(d, &da) == SETAE_OK && da.array.spacing == 5 && da.array.b == 1);
  CHECK(setae_scene_set_param(d, "foundation.b", 1.5, err, sizeof err) == SETAE_OK);
  CHECK(setae_scene_set_param(d, "foundation.l", 3, err, sizeof err) == SETAE_OK);
  CHECK(setae_scene_set_param(d, "foundation.E_inf", 2, err, sizeof err) == SETAE_OK);
  CHECK(setae_scene_discrete(d, &da) == SETAE_OK && da.array.b == 1.5 && da.array.l == 3 &&
        da.array.E_inf == 2 && da.array.spacing == 5 && da.backing.type == SETAE_BACKING_LAYER);
  /* spacing <= 2b is refused and changes nothing */
  CHECK(setae_scene_set_param(d, "foundation.spacing", 2, err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(setae_scene_discrete(d, &da) == SETAE_OK && da.array.spacing == 5);
done:
  setae_scene_free(&w);
  setae_scene_free(&f);
  setae_scene_free(&d);
}

/* The grid is row-major: the first key slowest. */
static void grid_should_be_in_row_major_order(void) {
  setae_scene *sc = load("winkler_slp.ini");
  if (!sc) return;
  setae_sweep *s = NULL;
  char err[512];
  CHECK(setae_sweep_create(sc, &s) == SETAE_OK);
  CHECK(setae_sweep_add_vary(s, "protocol.V=0.01,0.02", err, sizeof err) == SETAE_OK);
  CHECK(setae_sweep_add_vary(s, "protocol.t_hold=1:3:3", err, sizeof err) == SETAE_OK);
  CHECK(setae_sweep_prepare(s, 0, err, sizeof err) == SETAE_OK);
  CHECK(setae_sweep_npoints(s) == 6 && setae_sweep_dim(s, 0) == 2 && setae_sweep_dim(s, 1) == 3);
  static const double want[6][2] = {{0.01, 1}, {0.01, 2}, {0.01, 3},
                                    {0.02, 1}, {0.02, 2}, {0.02, 3}};
  for (size_t i = 0; i < 6; i++) {
    double x[2];
    CHECK(setae_sweep_point(s, i, x) == SETAE_OK && x[0] == want[i][0] && x[1] == want[i][1]);
  }
  double x[2];
  CHECK(setae_sweep_point(s, 6, x) == SETAE_ERR_INVALID);
  setae_sweep_free(&s);
  setae_scene_free(&sc);
}

/* Every one of the N strata of each range holds exactly one sample; the same seed gives the
 * same design, another seed another one; log ranges are stratified in log. */
static void lhs_should_hit_each_stratum_once(void) {
  setae_scene *sc = load("winkler_slp.ini");
  if (!sc) return;
  enum { N = 37 };
  double d1[N][3], d2[N][3], d3[N][3];
  double(*d[3])[3] = {d1, d2, d3};
  unsigned long seeds[3] = {7, 7, 8};
  for (int r = 0; r < 3; r++) {
    setae_sweep *s = NULL;
    char err[512];
    CHECK(setae_sweep_create(sc, &s) == SETAE_OK);
    CHECK(setae_sweep_add_vary(s, "protocol.V=0.01:0.05:2", err, sizeof err) == SETAE_OK);
    CHECK(setae_sweep_add_vary(s, "protocol.t_hold=0.1:1000:5:log", err, sizeof err) == SETAE_OK);
    CHECK(setae_sweep_add_vary(s, "adhesion.dl_max=0.01,0.02,0.03", err, sizeof err) == SETAE_OK);
    CHECK(setae_sweep_set_lhs(s, N, seeds[r]) == SETAE_OK);
    CHECK(setae_sweep_prepare(s, 0, err, sizeof err) == SETAE_OK);
    CHECK(setae_sweep_npoints(s) == N && setae_sweep_is_lhs(s));
    for (size_t i = 0; i < N; i++)
      setae_sweep_point(s, i, d[r][i]);
    setae_sweep_free(&s);
  }
  int hit_v[N] = {0}, hit_t[N] = {0}, list_count[3] = {0};
  for (size_t i = 0; i < N; i++) {
    double qv = (d1[i][0] - 0.01) / 0.04, qt = (log10(d1[i][1]) + 1) / 4;
    CHECK(qv >= 0 && qv < 1 && qt >= 0 && qt < 1);
    int sv = (int)floor(qv * N), st = (int)floor(qt * N);
    if (sv >= 0 && sv < N) hit_v[sv]++;
    if (st >= 0 && st < N) hit_t[st]++;
    for (int k = 0; k < 3; k++)
      list_count[k] += d1[i][2] == 0.01 * (k + 1);
  }
  for (int k = 0; k < N; k++)
    CHECK(hit_v[k] == 1 && hit_t[k] == 1);
  /* the list: strata of 1/3 each hold 12 or 13 of the 37 samples */
  for (int k = 0; k < 3; k++)
    CHECK(list_count[k] == 12 || list_count[k] == 13);
  CHECK(list_count[0] + list_count[1] + list_count[2] == N);
  CHECK(memcmp(d1, d2, sizeof d1) == 0);
  CHECK(memcmp(d1, d3, sizeof d1) != 0);
  setae_scene_free(&sc);
}

/* Reads a whole file into a new string (NULL if it cannot). */
static char *slurp(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *b = malloc((size_t)n + 1);
  if (b && fread(b, 1, (size_t)n, f) != (size_t)n) {
    free(b);
    b = NULL;
  }
  if (b) b[n] = 0;
  fclose(f);
  return b;
}

static int write_map(const setae_sweep *s, const char *path) {
  char err[512];
  setae_output *o = NULL;
  int st = setae_output_begin(&o);
  if (!st) st = setae_output_add_sweep(o, path, s, err, sizeof err);
  if (!st) st = setae_output_commit(o, err, sizeof err);
  if (st) fprintf(stderr, "%s\n", err);
  setae_output_abort(&o);
  return st;
}

/* A sweep over the scene with the given --vary arguments, on `threads` threads. */
static setae_sweep *run(const char *scene, const char *const *vary, size_t nv, unsigned threads) {
  setae_scene *sc = load(scene);
  if (!sc) return NULL;
  setae_sweep *s = NULL;
  char err[512];
  int st = setae_sweep_create(sc, &s);
  for (size_t k = 0; k < nv && !st; k++)
    st = setae_sweep_add_vary(s, vary[k], err, sizeof err);
  if (!st) st = setae_sweep_prepare(s, 0, err, sizeof err);
  if (!st) st = setae_sweep_set_threads(s, threads);
  if (!st) st = setae_sweep_run(s, err, sizeof err);
  if (st) {
    fprintf(stderr, "%s: %s\n", scene, err);
    setae_sweep_free(&s);
  }
  setae_scene_free(&sc);
  return s;
}

/* A failed point is a row with its status and message and no number; the sweep goes on. */
static void failed_point_should_be_a_row_without_numbers(void) {
  const char *vary[] = {"protocol.t_hold=10,1e-70,20"};
  setae_sweep *s = run("winkler_slp.ini", vary, 1, 2);
  CHECK(s != NULL);
  if (!s) return;
  CHECK(setae_sweep_ndone(s) == 3 && setae_sweep_nfailed(s) == 1);
  CHECK(!strcmp(setae_sweep_status(s, 0), "ok") && !strcmp(setae_sweep_status(s, 2), "ok"));
  CHECK(!strcmp(setae_sweep_status(s, 1), "invalid"));
  CHECK(strstr(setae_sweep_message(s, 1), "protocol.t_hold") != NULL);
  CHECK(setae_sweep_cell(s, 1, "Q_pulloff") == NULL && setae_sweep_cell(s, 1, "status") == NULL);
  CHECK(setae_sweep_cell(s, 0, "Q_pulloff") != NULL);
  CHECK(!strcmp(setae_sweep_cell(s, 2, "law"), "slp"));
  CHECK(write_map(s, at("f.csv")) == SETAE_OK);
  char *t = slurp(at("f.csv"));
  CHECK(t != NULL);
  if (t) {
    /* header, 3 rows, no partial marker; the failed row has only empty cells after its message */
    CHECK(!strncmp(t, "protocol.t_hold,status,message,foundation,", 42));
    const char *r1 = strstr(t, "\n1e-70,invalid,");
    CHECK(r1 != NULL);
    if (r1) {
      const char *e = strchr(r1 + 1, '\n');
      const char *q = strstr(r1, "(invalid argument)");
      CHECK(q && e && q < e);
      for (const char *p = q ? q + strlen("(invalid argument)") : e; p && e && p < e; p++)
        CHECK(*p == ',');
    }
    CHECK(strstr(t, "# partial") == NULL);
    int lines = 0;
    for (const char *p = t; *p; p++)
      lines += *p == '\n';
    CHECK(lines == 4);
    free(t);
  }
  setae_sweep_free(&s);
}

/* Rows: stored ones read back; malformed buffers refused; a stopped sweep writes a partial map. */
static void rows_should_serialize_and_partial_maps_be_marked(void) {
  setae_scene *sc = load("winkler_slp.ini");
  if (!sc) return;
  setae_sweep *s = NULL;
  char err[512];
  CHECK(setae_sweep_create(sc, &s) == SETAE_OK);
  CHECK(setae_sweep_add_vary(s, "protocol.V=0.01:0.04:4", err, sizeof err) == SETAE_OK);
  CHECK(setae_sweep_prepare(s, 0, err, sizeof err) == SETAE_OK);
  char *buf = NULL;
  size_t len = 0;
  CHECK(setae_sweep_run_point(s, 2, &buf, &len) == SETAE_OK && buf && len > 10);
  CHECK(setae_sweep_store_row(s, 2, buf, len) == SETAE_OK);
  CHECK(setae_sweep_point_done(s, 2) && !setae_sweep_point_done(s, 0));
  CHECK(setae_sweep_ndone(s) == 1 && setae_sweep_nfailed(s) == 0);
  CHECK(setae_sweep_store_row(s, 2, buf, len) == SETAE_OK && setae_sweep_ndone(s) == 1);
  CHECK(setae_sweep_store_row(s, 0, buf, len - 1) == SETAE_ERR_INVALID);   /* no final NUL */
  CHECK(setae_sweep_store_row(s, 0, "ok\0\0key", 8) == SETAE_ERR_INVALID); /* key alone */
  CHECK(setae_sweep_store_row(s, 9, buf, len) == SETAE_ERR_INVALID);
  /* a row with a comma, a quote and blanks in its text is quoted */
  static const char odd[] = "solver\0IDA said \"no\", at t = 1\0law\0 slp\0";
  CHECK(setae_sweep_store_row(s, 3, odd, sizeof odd - 1) == SETAE_OK);
  CHECK(setae_sweep_nfailed(s) == 1);
  CHECK(write_map(s, at("p.csv")) == SETAE_OK);
  char *t = slurp(at("p.csv"));
  CHECK(t != NULL);
  if (t) {
    CHECK(strstr(t, "\n0.04,solver,\"IDA said \"\"no\"\", at t = 1\",,") != NULL);
    CHECK(strstr(t, ",\" slp\",") != NULL);
    size_t n = strlen(t);
    const char *last = "# partial: 2 of 4 points finished (stopped)\n";
    CHECK(n > strlen(last) && !strcmp(t + n - strlen(last), last));
    CHECK(strstr(t, "\n0.01,") == NULL); /* unfinished points have no row */
    free(t);
  }
  free(buf);
  /* a requested stop before the run: no point is run */
  setae_sweep_request_stop(s);
  CHECK(setae_sweep_stop_requested(s));
  CHECK(setae_sweep_run(s, err, sizeof err) == SETAE_ERR_STATE && strstr(err, "stopped"));
  CHECK(setae_sweep_ndone(s) == 2);
  setae_sweep_free(&s);
  setae_scene_free(&sc);
  CHECK(!strcmp(setae_sweep_status_name(SETAE_ERR_SOLVER), "solver"));
  CHECK(!strcmp(setae_sweep_status_name(SETAE_OK), "ok"));
  CHECK(!strcmp(setae_sweep_status_name(12345), "unknown"));
}

/* The same ~20 points on 1 and on 2 threads: the same bytes, cell by cell (each number is
 * written as the shortest text that reads back as the same double, so equal text is equal
 * bits) and in the map file. */
static void threads_should_not_change_a_bit(void) {
  static const struct {
    const char *scene;
    const char *vary[2];
    size_t nv;
  } cases[] = {
      {"winkler_slp.ini", {"protocol.V=0.01:0.04:3", "protocol.t_hold=1,10"}, 2},
      {"schapery_standard_solid.ini", {"protocol.V=0.001:0.01:4:log", NULL}, 1},
      {"fibrillar_force_slp.ini", {"protocol.Q_max=0.005,0.01", "protocol.V=0.001,0.004"}, 2},
      {"pc_winkler.ini", {"adhesion.p_c=0.0005,0.001,0.002", NULL}, 1},
      {"discrete_flat_layer.ini", {"adhesion.P_c=0.3,0.5,0.8", NULL}, 1},
  };
  size_t total = 0;
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
    setae_sweep *a = run(cases[c].scene, cases[c].vary, cases[c].nv, 1);
    setae_sweep *b = run(cases[c].scene, cases[c].vary, cases[c].nv, 2);
    CHECK(a && b);
    if (a && b) {
      size_t n = setae_sweep_npoints(a);
      CHECK(n == setae_sweep_npoints(b) && n >= 3);
      CHECK(setae_sweep_nfailed(a) == 0); /* every case runs: a failure would hide the bits */
      total += n;
      for (size_t i = 0; i < n; i++) {
        char *ra = NULL, *rb = NULL;
        size_t la = 0, lb = 0;
        /* the serialized rows of a fresh run of the point, and the stored cells */
        CHECK(setae_sweep_run_point(a, i, &ra, &la) == SETAE_OK);
        CHECK(setae_sweep_run_point(b, i, &rb, &lb) == SETAE_OK);
        CHECK(la == lb && ra && rb && memcmp(ra, rb, la) == 0);
        free(ra);
        free(rb);
        static const char *keys[] = {"Q_pulloff", "t_inc", "t_end", "t_pulloff", "steps"};
        for (size_t k = 0; k < 5; k++) {
          const char *ca = setae_sweep_cell(a, i, keys[k]), *cb = setae_sweep_cell(b, i, keys[k]);
          CHECK((!ca && !cb) || (ca && cb && !strcmp(ca, cb)));
        }
        double q;
        const char *cq = setae_sweep_cell(a, i, "Q_pulloff");
        CHECK(cq && setae_parse_number(cq, &q) == SETAE_NUMBER_OK && q < 0);
      }
      CHECK(write_map(a, at("a.csv")) == SETAE_OK && write_map(b, at("b.csv")) == SETAE_OK);
      char *ta = slurp(at("a.csv")), *tb = slurp(at("b.csv"));
      CHECK(ta && tb && !strcmp(ta, tb));
      free(ta);
      free(tb);
    }
    setae_sweep_free(&a);
    setae_sweep_free(&b);
  }
  CHECK(total == 20);
}

/* A sweep's point is the run of the scene with the key set: compared with setae_scene_set_param
 * and a run with the scene's own output times (which shape IDA's steps, so a few rtol apart). */
static void point_should_equal_a_run_of_the_edited_scene(void) {
  const char *vary[] = {"protocol.V=0.005,0.04"};
  setae_sweep *s = run("schapery_standard_solid.ini", vary, 1, 2);
  setae_scene *sc = load("schapery_standard_solid.ini");
  CHECK(s && sc);
  if (s && sc) {
    char err[256];
    CHECK(setae_scene_set_param(sc, "protocol.V", 0.04, err, sizeof err) == SETAE_OK);
    setae_solver *sv = NULL;
    CHECK(setae_solver_create(sc, &sv) == SETAE_OK && setae_solver_run(sv) == SETAE_OK);
    const setae_summary *S = setae_solver_summary(sv);
    double q, t;
    CHECK(setae_parse_number(setae_sweep_cell(s, 1, "Q_pulloff"), &q) == SETAE_NUMBER_OK);
    CHECK(setae_parse_number(setae_sweep_cell(s, 1, "t_inc"), &t) == SETAE_NUMBER_OK);
    CHECK_CLOSE(q, S->Q_pulloff, 1e-6);
    CHECK_CLOSE(t, S->t_inc, 1e-6);
    CHECK(!strcmp(setae_sweep_cell(s, 1, "V"), "0.04"));
    setae_solver_free(&sv);
  }
  setae_sweep_free(&s);
  setae_scene_free(&sc);
}

int main(int argc, char **argv) {
  models = argc > 1 ? argv[1] : "models";
  snprintf(dir, sizeof dir, "/tmp/setae_sweep_XXXXXX");
  if (!mkdtemp(dir)) return 1;
  good_specs_should_parse();
  bad_specs_should_say_what_was_expected();
  bad_keys_and_designs_should_be_refused();
  new_scene_keys_should_set_what_they_name();
  grid_should_be_in_row_major_order();
  lhs_should_hit_each_stratum_once();
  failed_point_should_be_a_row_without_numbers();
  rows_should_serialize_and_partial_maps_be_marked();
  threads_should_not_change_a_bit();
  point_should_equal_a_run_of_the_edited_scene();
  (void)put;
  (void)holds;
  static const char *files[] = {"f.csv", "p.csv", "a.csv", "b.csv"};
  for (size_t k = 0; k < 4; k++)
    remove(at(files[k]));
  CHECK(entries() == 0);
  rmdir(dir);
  CHECK_DONE();
}
