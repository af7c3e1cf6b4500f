/* test_threads_fftw.c: discrete runs on the FFT path from threads of the caller's own, with no
 * set-up call first (as a Python binding or a user's own thread pool does), while another thread
 * reads and writes FFTW's wisdom. FFTW's planner and wisdom are process-wide and only
 * fftw_execute is thread-safe by itself; setae takes one mutex for them (util/numerics.c). Every
 * threaded run must equal the serial run bit for bit (FFTW_ESTIMATE plans below 4000 pillars are
 * deterministic). Before the planner was made safe on every path this crashed under ASan
 * (a double free in fftw_plan_dft_r2c_2d), now and then. */
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "setae/discrete.h"
#include "setae/error.h"
#include "setae/io.h"
#include "setae/scene.h"

static char scene_path[4096];
enum { THREADS = 4, REPEAT = 6 };

typedef struct {
  double Q_pulloff, t_end, Q_m;
  int st;
} result;

static result run_once(void) {
  result r = {0, 0, 0, -1};
  setae_scene *sc = NULL;
  char err[512] = "";
  if (setae_scene_load(scene_path, &sc, err, sizeof err) != SETAE_OK) {
    fprintf(stderr, "%s\n", err);
    return r;
  }
  setae_discrete *d = NULL;
  r.st = setae_discrete_create(sc, &d, err, sizeof err);
  if (!r.st) r.st = setae_discrete_set_linalg(d, SETAE_DISCRETE_LINALG_FFT);
  if (!r.st) r.st = setae_discrete_run(d);
  if (!r.st) {
    const setae_discrete_summary *s = setae_discrete_get_summary(d);
    r.Q_pulloff = s->Q_pulloff;
    r.t_end = s->t_end;
    r.Q_m = s->Q_m;
  }
  setae_discrete_free(&d);
  setae_scene_free(&sc);
  return r;
}

static void *worker(void *arg) {
  result *out = arg;
  for (int k = 0; k < REPEAT; k++) out[k] = run_once();
  return NULL;
}

static void *wisdom(void *arg) {
  int *bad = arg;
  for (int k = 0; k < 40; k++) {
    char *w = setae_discrete_fft_wisdom_text();
    if (!w) *bad = 1;
    free(w);
  }
  return NULL;
}

int main(int argc, char **argv) {
  if (argc != 2) {
    fprintf(stderr, "usage: test_threads_fftw MODELS_DIR\n");
    return 2;
  }
  snprintf(scene_path, sizeof scene_path, "%s/discrete_sphere_halfspace.ini", argv[1]);
  pthread_t t[THREADS], tw;
  static result res[THREADS][REPEAT];
  int wbad = 0;
  /* threads first: no serial run may set anything up before them */
  for (int i = 0; i < THREADS; i++) CHECK(pthread_create(&t[i], NULL, worker, res[i]) == 0);
  CHECK(pthread_create(&tw, NULL, wisdom, &wbad) == 0);
  for (int i = 0; i < THREADS; i++) pthread_join(t[i], NULL);
  pthread_join(tw, NULL);
  CHECK(!wbad);
  result ref = run_once();
  CHECK(ref.st == SETAE_OK && ref.Q_pulloff < 0 && ref.Q_m > 0);
  int same = 0;
  for (int i = 0; i < THREADS; i++)
    for (int k = 0; k < REPEAT; k++) {
      CHECK(res[i][k].st == SETAE_OK);
      same += !memcmp(&res[i][k].Q_pulloff, &ref.Q_pulloff, sizeof ref.Q_pulloff) &&
              !memcmp(&res[i][k].t_end, &ref.t_end, sizeof ref.t_end) &&
              !memcmp(&res[i][k].Q_m, &ref.Q_m, sizeof ref.Q_m);
    }
  CHECK(same == THREADS * REPEAT);
  printf("%d threaded runs on the FFT path equal the serial run bit for bit (Q_pulloff = %.17g)\n",
         same, ref.Q_pulloff);
  CHECK_DONE();
}
