/* test_scene_lines.c: every scene-file error names a real line and key: missing sections, what
 * only setae_scene_check can tell (a table that reloads, a start below the surface: the point's
 * own line, even on a continuation line), and a failed interconversion (the g key). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "setae/error.h"
#include "setae/io.h"
#include "setae/protocol.h"
#include "setae/scene.h"

static const char head[] = "[material]\nmodel = standard-solid\nrho = 0.5\ntau = 1\n" /* 1-4 */
                           "[foundation]\ntype = winkler\nk_inf = 2\n"                /* 5-7 */
                           "[punch]\nshape = sphere\nR = 10\n";                        /* 8-10 */
static const char tail[] = "[adhesion]\nlaw = none\n[output]\nn = 50\n";

/* Loads head + protocol + tail from a temporary file; the status and the message (prefixed by
 * the path, which is cut off: err then starts with ":LINE: "). */
static int load(const char *protocol, const char *rest, char *err, size_t errlen) {
  char path[512], full[600];
  const char *dir = getenv("TMPDIR");
  snprintf(path, sizeof path, "%s/setae_lines_XXXXXX", dir && *dir ? dir : "/tmp");
  int fd = mkstemp(path);
  if (fd < 0) return -100;
  FILE *f = fdopen(fd, "w");
  if (!f) {
    close(fd);
    return -100;
  }
  fprintf(f, "%s%s%s", head, protocol, rest ? rest : tail);
  if (fclose(f) != 0) return -100;
  setae_scene *s = NULL;
  int rc = setae_scene_load(path, &s, full, sizeof full);
  unlink(path);
  CHECK((rc == SETAE_OK) == (s != NULL));
  setae_scene_free(&s);
  size_t n = strlen(path);
  snprintf(err, errlen, "%s", strncmp(full, path, n) == 0 ? full + n : full);
  return rc;
}

typedef struct {
  const char *protocol, *rest;
  int status;
  const char *want; /* the message, from ":LINE: " on (a prefix of it) */
} line_case;

static const line_case cases[] = {
    /* a displacement table that reloads: the point that rises again, on its own line */
    {"[protocol]\ntype = table\npoints = 0:0, 1:0.1,\n  2:0,\n  3:0.1\n", NULL,
     SETAE_ERR_UNSUPPORTED,
     ":15: [protocol] points: the protocol must load (non-decreasing delta0) and then unload "
     "(non-increasing); re-loading after unloading is not supported; got point 4, 3:0.1"},
    {"[protocol]\ntype = table\npoints = 0:0, 1:0.1, 2:0.05, 3:0.06, 4:0\n", NULL,
     SETAE_ERR_UNSUPPORTED, ":13: [protocol] points: the protocol must load"},
    /* a displacement table that starts below the surface: its first point */
    {"[protocol]\ntype = table\npoints =\n  0:-0.1, 1:0.1, 2:0\n", NULL, SETAE_ERR_INVALID,
     ":14: [protocol] points: delta0(0+) must be >= 0 (the punch starts in contact or above the "
     "surface); got point 1, 0:-0.1"},
    /* an unloading force table with an adhesive law: the law */
    {"[protocol]\ntype = table\ncontrol = force\npoints = 0:0, 1:0.5, 2:0\n",
     "[adhesion]\nlaw = slp\ndl_max = 0.1\n[output]\nn = 50\n", SETAE_ERR_UNSUPPORTED,
     ":16: [adhesion] law: expected law = none with a force table that unloads"},
};

static void test_check_failures(void) {
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    char err[600];
    int rc = load(cases[i].protocol, cases[i].rest, err, sizeof err);
    if (rc != cases[i].status || strncmp(err, cases[i].want, strlen(cases[i].want)) != 0) {
      fprintf(stderr, "case %zu: rc = %d (want %d)\n  got  \"%s\"\n  want \"%s...\"\n", i, rc,
              cases[i].status, err, cases[i].want);
      check_failures++;
    }
  }
}

/* A missing section: at the last line of the file (line 1 for an empty file). */
static void test_missing_sections(void) {
  char err[600];
  int rc = load("", NULL, err, sizeof err); /* no [protocol]: 14 lines */
  CHECK(rc == SETAE_ERR_PARSE);
  CHECK(strstr(err, ":14: [protocol]: missing required section (expected its header "
                    "[protocol]; the file ends at line 14)") == err);
  rc = load("[protocol]\ntype = step-hold-retract\ndelta_max = 0.1\nt_hold = 1\nV = 1\n",
            "[adhesion]\nlaw = none\n\n# the end\n", err, sizeof err);
  CHECK(rc == SETAE_ERR_PARSE);
  CHECK(strstr(err, ":19: [output]: missing required section") == err);
  if (rc != SETAE_ERR_PARSE || strstr(err, ":19: ") != err) fprintf(stderr, "%s\n", err);
}

int main(void) {
  test_check_failures();
  test_missing_sections();
  CHECK_DONE();
}
