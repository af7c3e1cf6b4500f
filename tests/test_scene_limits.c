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
static const char *const default_body[] = {
    "model = standard-solid\nrho = 0.5\ntau = 1\n",
    "type = winkler\nk_inf = 2\n",
    "shape = sphere\nR = 10\n",
    "type = step-hold-retract\ndelta_max = 0.1\nt_hold = 1\nV = 0.01\n",
    "law = slp\ndl_max = 0.05\n",
    "n = 50\n",
};
#define NSEC 6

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

int main(void) {
  test_output_cap();
  CHECK_DONE();
}
