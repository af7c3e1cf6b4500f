/* The discrete engine's memory estimate (setae_discrete_estimate, engine.c run_bytes) for the
 * reduced engine (issue 19), against what a run takes, and the refusal of a patch that does not
 * fit, before anything is allocated:
 *  1. the estimate against the peak RSS increase of a run (getrusage ru_maxrss in a child process
 *     of its own, before and after; the run is cut at t_stop = 1, after its set-up, its first
 *     basis and some steps: every array of the engine is allocated at set-up), for N ~ 2e4 and
 *     ~8e4 on the FFT path (the second with two pillar snapshots): estimate >= measured and
 *     estimate <= 1.5 x measured (measured here: 1.28 and 1.21; the earlier formula gave 1.66 and
 *     1.38, and AUTO was estimated with IDA's formula, 2.0x at N ~ 2e4). Not checked under
 *     AddressSanitizer (its shadow memory, redzones and quarantine are in the RSS);
 *  2. AUTO is estimated as the reduced engine (the integrator the run picks under displacement
 *     and force control), below IDA's estimate;
 *  3. with SETAE_DISCRETE_MEMORY_LIMIT (a smaller machine, for tests) below the estimate, create
 *     (AUTO, displacement) and a run with --method reduced are refused with the estimate's GB
 *     and "reduced engine" in the message, with no RSS growth (nothing allocated); IDA under a
 *     limit between the two estimates is refused with its own estimate while reduced runs. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "check.h"
#include "setae/discrete.h"
#include "setae/error.h"
#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/scene.h"

#if defined(__SANITIZE_ADDRESS__)
#define UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define UNDER_ASAN 1
#endif
#endif
#ifndef UNDER_ASAN
#define UNDER_ASAN 0
#endif

static const double PI = 3.14159265358979323846, S = 4.0;

/* The issue-10 scene (standard solid, Schapery P_c = 0.3, half-space, sphere, step-hold-retract)
 * on a patch of about n pillars, cut at t_stop. */
static setae_scene *scene_n(double n, setae_control ctl, double t_stop) {
  double radius = S * sqrt(n / PI), a = 0.8 * radius, R = a * a / 2;
  setae_scene *sc = NULL;
  setae_material *m = NULL;
  setae_protocol *p = NULL;
  int st = setae_scene_create(&sc);
  if (!st) st = setae_material_create_standard_solid(0.5, 1.0, &m);
  if (!st) st = setae_scene_set_material(sc, m);
  setae_discrete_array da = {{1.0, 0.5, 1.0, 4.0, S, SETAE_LATTICE_SQUARE, NAN},
                             {SETAE_BACKING_HALFSPACE, NAN, 0.5},
                             radius};
  if (!st) st = setae_scene_set_discrete(sc, &da);
  if (!st) st = setae_scene_set_sphere(sc, R);
  if (!st)
    st = setae_protocol_create_step_hold_retract(ctl, ctl == SETAE_CONTROL_FORCE ? 1.0 : 1.0,
                                                 10, 0.1, &p);
  if (!st) st = setae_scene_set_protocol(sc, p);
  if (!st) st = setae_scene_set_adhesion_schapery_force(sc, 0.3);
  if (!st) st = setae_scene_set_output(sc, 2, t_stop);
  setae_material_free(&m);
  setae_protocol_free(&p);
  CHECK(st == SETAE_OK);
  if (st) setae_scene_free(&sc);
  return sc;
}

static double maxrss_bytes(void) {
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return 1024.0 * (double)ru.ru_maxrss;
}

/* In a child process: create and run (method m, FFT path, npil snapshots) the scene of about n
 * pillars; out[0] = the estimate, out[1] = the peak RSS increase, out[2] = the status, out[3] =
 * the pillars; msg the engine's message. Returns 0 when the child reported. */
static int measure(double n, setae_discrete_method m, size_t npil, double out[4], char *msg,
                   size_t msglen) {
  int fd[2];
  if (pipe(fd) != 0) return -1;
  fflush(stdout);
  pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    close(fd[0]);
    char buf[32 + 400];
    double r[4] = {NAN, NAN, -1, 0};
    memset(buf, 0, sizeof buf);
    setae_scene *sc = scene_n(n, SETAE_CONTROL_DISPLACEMENT, 1.0);
    setae_discrete *d = NULL;
    double before = maxrss_bytes();
    int st = sc ? setae_discrete_create(sc, &d, buf + 32, 400) : SETAE_ERR_INVALID;
    if (st == SETAE_OK) {
      static const double tp[2] = {0.5, 1.0};
      st = setae_discrete_set_method(d, m);
      if (!st) st = setae_discrete_set_linalg(d, SETAE_DISCRETE_LINALG_FFT);
      if (!st && npil) st = setae_discrete_set_pillar_times(d, npil, tp);
      setae_discrete_cost c;
      if (!st) st = setae_discrete_estimate(d, &c);
      if (!st) {
        r[0] = c.bytes;
        st = setae_discrete_run(d);
        snprintf(buf + 32, 400, "%s", setae_discrete_message(d));
        const setae_discrete_summary *Su = setae_discrete_get_summary(d);
        if (Su) r[3] = (double)Su->n_pillars;
      }
    }
    r[1] = maxrss_bytes() - before;
    r[2] = st;
    memcpy(buf, r, sizeof r);
    ssize_t w = write(fd[1], buf, sizeof buf);
    setae_discrete_free(&d);
    setae_scene_free(&sc);
    _exit(w == (ssize_t)sizeof buf ? 0 : 1);
  }
  close(fd[1]);
  char buf[32 + 400];
  size_t got = 0;
  while (got < sizeof buf) {
    ssize_t k = read(fd[0], buf + got, sizeof buf - got);
    if (k <= 0) break;
    got += (size_t)k;
  }
  close(fd[0]);
  int wst = 0;
  waitpid(pid, &wst, 0);
  if (got != sizeof buf || !WIFEXITED(wst) || WEXITSTATUS(wst) != 0) return -1;
  memcpy(out, buf, 4 * sizeof(double));
  buf[sizeof buf - 1] = 0;
  snprintf(msg, msglen, "%s", buf + 32);
  return 0;
}

static double estimate_of(double n, setae_control ctl, setae_discrete_method m, size_t npil,
                          setae_discrete_method *picked) {
  setae_scene *sc = scene_n(n, ctl, 1.0);
  setae_discrete *d = NULL;
  double b = NAN;
  char msg[400];
  if (sc && setae_discrete_create(sc, &d, msg, sizeof msg) == SETAE_OK) {
    static const double tp[2] = {0.5, 1.0};
    setae_discrete_cost c;
    CHECK(setae_discrete_set_method(d, m) == SETAE_OK);
    CHECK(setae_discrete_set_linalg(d, SETAE_DISCRETE_LINALG_FFT) == SETAE_OK);
    if (npil) CHECK(setae_discrete_set_pillar_times(d, npil, tp) == SETAE_OK);
    if (setae_discrete_estimate(d, &c) == SETAE_OK) {
      b = c.bytes;
      if (picked) *picked = c.method;
    }
  }
  setae_discrete_free(&d);
  setae_scene_free(&sc);
  return b;
}

/* 1. estimate against the measured peak */
static void check_against_rss(void) {
  const double ns[2] = {2e4, 8e4};
  for (int k = 0; k < (UNDER_ASAN ? 1 : 2); k++) { /* ASan: the small one (no ratio checked) */
    double r[4];
    char msg[400];
    size_t npil = k == 1 ? 2 : 0;
    int ok = measure(ns[k], SETAE_DISCRETE_REDUCED, npil, r, msg, sizeof msg) == 0;
    CHECK(ok);
    if (!ok) continue;
    CHECK((int)r[2] == SETAE_OK);
    if ((int)r[2] != SETAE_OK) printf("run failed: %s\n", msg);
    double ratio = r[0] / r[1];
    printf("N = %.0f (%zu snapshots): estimate %.3f MB, measured peak RSS increase %.3f MB, "
           "ratio %.3f (%.0f B a pillar estimated, %.0f measured)\n",
           r[3], npil, r[0] / 1e6, r[1] / 1e6, ratio, r[0] / r[3], r[1] / r[3]);
    if (UNDER_ASAN) {
      printf("  (AddressSanitizer: the ratio is not checked)\n");
      CHECK(r[0] > 0 && r[1] > 0);
    } else {
      CHECK(r[0] >= r[1] && r[0] <= 1.5 * r[1]);
    }
  }
}

/* 2. AUTO is estimated as the integrator the run picks */
static void check_auto(void) {
  setae_discrete_method pk = SETAE_DISCRETE_AUTO;
  double a = estimate_of(2e4, SETAE_CONTROL_DISPLACEMENT, SETAE_DISCRETE_AUTO, 0, &pk);
  double r = estimate_of(2e4, SETAE_CONTROL_DISPLACEMENT, SETAE_DISCRETE_REDUCED, 0, NULL);
  double i = estimate_of(2e4, SETAE_CONTROL_DISPLACEMENT, SETAE_DISCRETE_IDA, 0, NULL);
  printf("N ~ 2e4: estimate AUTO %.4g, reduced %.4g, IDA %.4g bytes\n", a, r, i);
  CHECK(pk == SETAE_DISCRETE_REDUCED && a == r && r < i);
  double af = estimate_of(2e4, SETAE_CONTROL_FORCE, SETAE_DISCRETE_AUTO, 0, &pk);
  double fr = estimate_of(2e4, SETAE_CONTROL_FORCE, SETAE_DISCRETE_REDUCED, 0, NULL);
  double fi = estimate_of(2e4, SETAE_CONTROL_FORCE, SETAE_DISCRETE_IDA, 0, NULL);
  CHECK(pk == SETAE_DISCRETE_REDUCED && af == fr && fr < fi);
  /* snapshots: 96 bytes a pillar each (48, and the doubling growth of the array) */
  double r2 = estimate_of(2e4, SETAE_CONTROL_DISPLACEMENT, SETAE_DISCRETE_REDUCED, 2, NULL);
  CHECK(fabs((r2 - r) - 2 * 96 * 2e4) <= 1e-9 * r2);
}

/* 3. refused before allocation, with the estimate */
static void check_refusal(void) {
  double est = estimate_of(2e4, SETAE_CONTROL_DISPLACEMENT, SETAE_DISCRETE_REDUCED, 0, NULL);
  double ida = estimate_of(2e4, SETAE_CONTROL_DISPLACEMENT, SETAE_DISCRETE_IDA, 0, NULL);
  char want[64], lim[64];
  snprintf(want, sizeof want, "and %.3g GB in the reduced engine", est / 1e9);
  /* create, AUTO: refused with the reduced estimate, nothing allocated */
  snprintf(lim, sizeof lim, "%.17g", 0.9 * est);
  setenv("SETAE_DISCRETE_MEMORY_LIMIT", lim, 1);
  double r[4];
  char msg[400];
  int ok = measure(2e4, SETAE_DISCRETE_AUTO, 0, r, msg, sizeof msg) == 0;
  CHECK(ok);
  if (ok) {
    printf("limit %.4g: AUTO refused at create (%s): %s; RSS increase %.0f bytes\n", 0.9 * est,
           setae_strerror((int)r[2]), msg, r[1]);
    CHECK((int)r[2] == SETAE_ERR_INVALID && strstr(msg, want) != NULL);
    CHECK(!UNDER_ASAN ? r[1] < 0.05 * est : 1);
  }
  /* a run with --method reduced, the limit set after create */
  unsetenv("SETAE_DISCRETE_MEMORY_LIMIT");
  setae_scene *sc = scene_n(2e4, SETAE_CONTROL_DISPLACEMENT, 1.0);
  setae_discrete *d = NULL;
  if (sc && setae_discrete_create(sc, &d, msg, sizeof msg) == SETAE_OK) {
    setenv("SETAE_DISCRETE_MEMORY_LIMIT", lim, 1);
    CHECK(setae_discrete_set_method(d, SETAE_DISCRETE_REDUCED) == SETAE_OK);
    CHECK(setae_discrete_set_linalg(d, SETAE_DISCRETE_LINALG_FFT) == SETAE_OK);
    double before = maxrss_bytes();
    int st = setae_discrete_run(d);
    double grew = maxrss_bytes() - before;
    printf("--method reduced: %s: %s; RSS increase %.0f bytes\n", setae_strerror(st),
           setae_discrete_message(d), grew);
    CHECK(st == SETAE_ERR_INVALID && strstr(setae_discrete_message(d), want) != NULL);
    CHECK(!UNDER_ASAN ? grew < 0.05 * est : 1);
    /* between the two estimates: IDA refused with its own, reduced runs */
    snprintf(lim, sizeof lim, "%.17g", 0.5 * (est + ida));
    setenv("SETAE_DISCRETE_MEMORY_LIMIT", lim, 1);
    CHECK(setae_discrete_set_method(d, SETAE_DISCRETE_IDA) == SETAE_OK);
    st = setae_discrete_run(d);
    snprintf(want, sizeof want, "and %.3g GB (this machine", ida / 1e9);
    printf("--method ida under %.4g: %s: %s\n", 0.5 * (est + ida), setae_strerror(st),
           setae_discrete_message(d));
    CHECK(st == SETAE_ERR_INVALID && strstr(setae_discrete_message(d), want) != NULL);
    CHECK(setae_discrete_set_method(d, SETAE_DISCRETE_REDUCED) == SETAE_OK);
    st = setae_discrete_run(d);
    printf("--method reduced under %.4g: %s\n", 0.5 * (est + ida), setae_strerror(st));
    CHECK(st == SETAE_OK);
  } else
    CHECK(0);
  unsetenv("SETAE_DISCRETE_MEMORY_LIMIT");
  setae_discrete_free(&d);
  setae_scene_free(&sc);
}

int main(void) {
  check_auto();
  check_refusal();
  check_against_rss();
  CHECK_DONE();
}
