/* scaling.c: cost of setae's IDA solver against the number of output points and the length of
 * the protocol (the dwell t_m and the retraction time), for the standard-solid Schapery scene at
 * rtol 1e-8. Writes CSV: kind,value,cpu_s,steps. Usage: setae_scaling SRC_DIR OUT_CSV. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "setae/io.h"
#include "setae/protocol.h"
#include "setae/scene.h"
#include "setae/solver.h"

static double cpu_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* median CPU of 5 runs with nout outputs on [0, t_end]; steps of the last run */
static double timed(const setae_scene *sc, size_t nout, long *steps) {
  double c[5];
  for (int r = 0; r < 5; r++) {
    setae_solver *sv = NULL;
    setae_solver_create(sc, &sv);
    setae_solver_set_rtol(sv, 1e-8);
    setae_solver_set_event_rows(sv, 0);
    double t0 = cpu_now();
    setae_solver_run(sv);
    c[r] = cpu_now() - t0;
    *steps = setae_solver_summary(sv) ? setae_solver_summary(sv)->steps : -1;
    setae_solver_free(&sv);
  }
  for (int i = 0; i < 5; i++)
    for (int j = i + 1; j < 5; j++)
      if (c[j] < c[i]) {
        double x = c[i];
        c[i] = c[j];
        c[j] = x;
      }
  (void)nout;
  return c[2];
}

int main(int argc, char **argv) {
  if (argc < 3) return 2;
  char path[1024], err[512];
  snprintf(path, sizeof path, "%s/models/schapery_winkler.ini", argv[1]);
  setae_scene *sc = NULL;
  if (setae_scene_load(path, &sc, err, sizeof err)) {
    fprintf(stderr, "%s\n", err);
    return 2;
  }
  FILE *f = fopen(argv[2], "w");
  if (!f) return 2;
  fprintf(f, "kind,value,cpu_s,steps\n");
  long steps;
  /* the number of output points (t_stop fixed so that they span the same interval) */
  for (size_t n = 10; n <= 1000000; n *= 10) {
    setae_scene_set_output(sc, n, 20.0);
    double c = timed(sc, n, &steps);
    fprintf(f, "outputs,%zu,%.6g,%ld\n", n, c, steps);
    fprintf(stderr, "outputs %zu: %.3g ms, %ld steps\n", n, 1e3 * c, steps);
  }
  /* the length of the protocol: a slower retraction over a longer time, same dwell */
  setae_scene_set_output(sc, 101, NAN);
  for (double L = 1; L <= 1000; L *= 10) {
    setae_protocol *p = NULL;
    setae_protocol_create_step_hold_retract(SETAE_CONTROL_DISPLACEMENT, 0.1, 10, 0.02 / L, &p);
    setae_scene_set_protocol(sc, p);
    setae_protocol_free(&p);
    double c = timed(sc, 101, &steps);
    fprintf(f, "retraction_time,%g,%.6g,%ld\n", 5 * L, c, steps);
    fprintf(stderr, "retraction time %g: %.3g ms, %ld steps\n", 5 * L, 1e3 * c, steps);
  }
  /* a protocol of many cycles of the same hold-retract table is not supported (load then unload);
   * the dwell is lengthened instead */
  for (double tm = 10; tm <= 1e5; tm *= 10) {
    setae_protocol *p = NULL;
    setae_protocol_create_step_hold_retract(SETAE_CONTROL_DISPLACEMENT, 0.1, tm, 0.02, &p);
    setae_scene_set_protocol(sc, p);
    setae_protocol_free(&p);
    double c = timed(sc, 101, &steps);
    fprintf(f, "dwell,%g,%.6g,%ld\n", tm, c, steps);
    fprintf(stderr, "dwell %g: %.3g ms, %ld steps\n", tm, 1e3 * c, steps);
  }
  fclose(f);
  setae_scene_free(&sc);
  return 0;
}
