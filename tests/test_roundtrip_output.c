/* test_roundtrip_output.c (issue 21, "outputs that read back in"): what `setae run` writes reads
 * back exactly. On shipped scenes (models/, argv[1]):
 *   - every number of the CSV parses (strtod) to the double the run holds (no digit lost);
 *   - the output grid: time k is t0 + k dt exactly, i.e. the double nearest to k T/(n - 1)
 *     (checked with an exact residual in long double, independent of the library's code), and on
 *     a grid of dt = 0.05 the decimal k * 0.05 itself;
 *   - no duplicate rows (an event at a grid time is one row), no two homogenized rows at one t;
 *   - the rows from full detachment on are detached, the last one too; a hold's rows are hold. */
#define _POSIX_C_SOURCE 200809L
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "setae/discrete.h"
#include "setae/error.h"
#include "setae/io.h"
#include "setae/scene.h"
#include "setae/solver.h"

static const char *models = "models";
static char csv[128];

typedef struct {
  double v[4];
  char phase[32];
} crow;

/* the CSV's rows (header skipped); n rows, or -1 */
static long read_csv(const char *path, crow *rows, long max) {
  FILE *f = fopen(path, "r");
  if (!f) return -1;
  char line[512];
  long n = 0;
  if (!fgets(line, sizeof line, f)) n = -1;
  while (n >= 0 && n < max && fgets(line, sizeof line, f)) {
    char *p = line, *e;
    for (int i = 0; i < 4; i++) {
      rows[n].v[i] = strtod(p, &e);
      if (e == p || *e != ',') {
        n = -1;
        break;
      }
      p = e + 1;
    }
    if (n < 0) break;
    p[strcspn(p, "\r\n")] = 0;
    snprintf(rows[n].phase, sizeof rows[n].phase, "%s", p);
    n++;
  }
  fclose(f);
  return n;
}

static int same(double a, double b) { return a == b || (isnan(a) && isnan(b)); }

/* q is the double nearest to k T / N: the residual q N - k T, exact in long double (64-bit
 * significand: q N and k T each fit), is at most half of N ulp(q) */
static int nearest(double q, size_t k, double T, size_t N) {
  long double r = (long double)q * (long double)N - (long double)k * (long double)T;
  long double u = (long double)(nextafter(q, INFINITY) - q), d = (long double)(q - nextafter(q, -INFINITY));
  return fabsl(r) <= 0.5L * (long double)N * (r > 0 ? d : u);
}

static setae_solver *run(const char *name, setae_scene **sc) {
  char path[512], err[512];
  snprintf(path, sizeof path, "%s/%s", models, name);
  *sc = NULL;
  if (setae_scene_load(path, sc, err, sizeof err)) {
    fprintf(stderr, "%s: %s\n", name, err);
    return NULL;
  }
  setae_solver *sv = NULL;
  if (setae_solver_create(*sc, &sv) || setae_solver_run(sv)) {
    fprintf(stderr, "%s: run failed: %s\n", name, sv ? setae_solver_message(sv) : "");
    setae_solver_free(&sv);
    return NULL;
  }
  return sv;
}

/* the CSV of a homogenized run against its rows; returns the CSV's rows (caller frees) */
static crow *check_homogenized(const char *name, double dt_decimal, size_t *ncsv) {
  setae_scene *sc = NULL;
  setae_solver *sv = run(name, &sc);
  CHECK(sv != NULL);
  if (!sv) return NULL;
  char err[512];
  CHECK(setae_write_csv(csv, sv, err, sizeof err) == SETAE_OK);
  const setae_row *r = setae_solver_rows(sv);
  const size_t nr = setae_solver_nrows(sv);
  const setae_summary *S = setae_solver_summary(sv);
  crow *c = calloc(nr + 1, sizeof *c);
  long n = c ? read_csv(csv, c, (long)nr + 1) : -1;
  CHECK(n > 0);
  /* the grid: the non-event rows, n of them over [0, T] */
  size_t ng = 0;
  for (size_t k = 0; k < nr; k++) ng += !r[k].is_event;
  double T = 0;
  for (size_t k = 0; k < nr; k++)
    if (!r[k].is_event) T = r[k].t;
  int bad_grid = 0, bad_dec = 0;
  for (size_t k = 0, g = 0; k < nr; k++) {
    if (r[k].is_event) continue;
    if (!nearest(r[k].t, g, T, ng - 1) && !bad_grid++)
      fprintf(stderr, "%s: grid time %zu = %.17g is not the double nearest to %zu T/%zu\n", name,
              g, r[k].t, g, ng - 1);
    if (dt_decimal > 0) { /* dt = 0.05: time g is the decimal 5g/100 */
      char d[64];
      snprintf(d, sizeof d, "%zu.%02zu", g * 5 / 100, g * 5 % 100);
      if (strtod(d, NULL) != r[k].t && !bad_dec++)
        fprintf(stderr, "%s: grid time %zu = %.17g, not %s\n", name, g, r[k].t, d);
    }
    g++;
  }
  CHECK(ng == setae_scene_output_n(sc));
  CHECK(bad_grid == 0);
  CHECK(bad_dec == 0);
  /* every CSV row is a row of the run, exactly; no two at one t; times rise */
  size_t j = 0;
  int bad_rt = 0;
  for (long i = 0; i < n; i++) {
    while (j < nr && !(r[j].t == c[i].v[0] && same(r[j].delta, c[i].v[1]) && r[j].a == c[i].v[2] &&
                       r[j].Q == c[i].v[3]))
      j++;
    if (j == nr && !bad_rt++)
      fprintf(stderr, "%s: CSV row %ld (t = %.17g) is not a row of the run to the last bit\n",
              name, i + 2, c[i].v[0]);
    if (j == nr) break;
    if (i > 0) CHECK(c[i].v[0] > c[i - 1].v[0]);
  }
  CHECK(bad_rt == 0);
  /* a detached run: every row from t_end on, the last one too, is detached */
  if (S->detached) {
    CHECK(!strcmp(c[n - 1].phase, "detached"));
    for (long i = 0; i < n; i++)
      if (c[i].v[0] >= S->t_end && strcmp(c[i].phase, "detached")) {
        fprintf(stderr, "%s: row at t = %.17g >= t_end = %.17g is %s\n", name, c[i].v[0], S->t_end,
                c[i].phase);
        CHECK(0);
        break;
      }
  }
  *ncsv = (size_t)n;
  setae_solver_free(&sv);
  setae_scene_free(&sc);
  return c;
}

/* the phase of every row with t in (lo, hi] is want */
static void phases_in(const char *name, const crow *c, size_t n, double lo, double hi,
                      const char *want) {
  size_t seen = 0;
  for (size_t i = 0; i < n; i++) {
    if (!(c[i].v[0] > lo && c[i].v[0] <= hi)) continue;
    seen++;
    if (strcmp(c[i].phase, want)) {
      fprintf(stderr, "%s: row at t = %.17g is %s, not %s\n", name, c[i].v[0], c[i].phase, want);
      CHECK(0);
      return;
    }
  }
  CHECK(seen > 0);
}

/* grid_T: the end of the scene's grid when the protocol fixes it (a table's end), else 0 (the
 * grid then ends at the t_last of a first pass, which the summary does not tell) */
static void discrete_rows_should_round_trip(const char *name, double grid_T) {
  char path[512], err[512];
  snprintf(path, sizeof path, "%s/%s", models, name);
  setae_scene *sc = NULL;
  setae_discrete *d = NULL;
  CHECK(setae_scene_load(path, &sc, err, sizeof err) == SETAE_OK);
  CHECK(setae_discrete_create(sc, &d, err, sizeof err) == SETAE_OK);
  CHECK(d && setae_discrete_run(d) == SETAE_OK);
  setae_output *o = NULL;
  CHECK(setae_output_begin(&o) == SETAE_OK);
  CHECK(setae_output_add_discrete_csv(o, csv, d, err, sizeof err) == SETAE_OK);
  CHECK(setae_output_commit(o, err, sizeof err) == SETAE_OK);
  setae_output_abort(&o);
  const setae_discrete_row *r = setae_discrete_rows(d);
  const size_t nr = setae_discrete_nrows(d);
  crow *c = calloc(nr + 1, sizeof *c);
  long n = c ? read_csv(csv, c, (long)nr + 1) : -1;
  CHECK(n > 0);
  size_t j = 0;
  int bad = 0, dup = 0;
  for (long i = 0; i < n && !bad; i++) {
    while (j < nr && !(r[j].t == c[i].v[0] && same(r[j].delta, c[i].v[1]) && r[j].a == c[i].v[2] &&
                       r[j].Q == c[i].v[3]))
      j++;
    bad = j == nr;
    if (i > 0 && c[i].v[0] == c[i - 1].v[0] && c[i].v[3] == c[i - 1].v[3] &&
        c[i].v[2] == c[i - 1].v[2] && !strcmp(c[i].phase, c[i - 1].phase))
      dup++;
  }
  if (bad) fprintf(stderr, "discrete: a CSV row is not a row of the run to the last bit\n");
  CHECK(!bad && dup == 0);
  /* the grid rows: the double nearest to k T/(n - 1), T = t_last (the engine stops at full
   * detachment: the grid's last time is then the detachment's event row) */
  const size_t N = setae_scene_output_n(sc) - 1;
  const double T = grid_T > 0 ? grid_T : 0;
  int bad_grid = 0;
  size_t g = 0;
  for (size_t k = 0; k < nr; k++)
    if (!r[k].is_event) bad_grid += T > 0 && !nearest(r[k].t, g, T, N), g++;
  if (bad_grid) fprintf(stderr, "discrete: %d grid times are not the nearest to k T/%zu\n", bad_grid, N);
  CHECK(g >= N && bad_grid == 0);
  free(c);
  setae_discrete_free(&d);
  setae_scene_free(&sc);
}

int main(int argc, char **argv) {
  if (argc > 1) models = argv[1];
  snprintf(csv, sizeof csv, "test_roundtrip_output_%ld.csv", (long)getpid());
  if (LDBL_MANT_DIG < 64) {
    printf("long double has %d bits: the exact grid residual needs 64, skipped\n", LDBL_MANT_DIG);
    return 0;
  }
  size_t n = 0;
  /* a table with a hold (2 to 10 at delta0 = 0.1) on a grid of dt = 0.05 over [0, 20] */
  crow *c = check_homogenized("winkler_table_ramp.ini", 0.05, &n);
  if (c) phases_in("winkler_table_ramp", c, n, 2, 10, "hold");
  if (c) phases_in("winkler_table_ramp", c, n, 0, 2, "loading");
  free(c);
  /* the default scene: step, hold to t = 10, retract to full detachment; the grid over [0, t_end] */
  c = check_homogenized("winkler_slp.ini", 0, &n);
  if (c) phases_in("winkler_slp", c, n, 0, 10, "hold");
  free(c);
  /* a force-controlled table and a fibrillar step */
  c = check_homogenized("fibrillar_force_table.ini", 0, &n);
  free(c);
  c = check_homogenized("pc_winkler.ini", 0, &n);
  free(c);
  discrete_rows_should_round_trip("discrete_sphere_halfspace.ini", 0);
  discrete_rows_should_round_trip("discrete_flat_layer.ini", 30);
  remove(csv);
  CHECK_DONE();
}
