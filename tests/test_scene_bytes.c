/* test_scene_bytes.c: the scene loader on the bytes of a line: NUL bytes, control characters,
 * line ends and the line-length limit, and messages that stay one printable line. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "setae/error.h"
#include "setae/io.h"
#include "setae/scene.h"

#ifndef SETAE_SCENE_LINE_MAX /* before it was declared (to build this test on older code) */
#define SETAE_SCENE_LINE_MAX 199
#endif

/* A valid scene; line 8 is "k_inf = 2.0". */
static const char base[] = "# base\n"                                             /* 1 */
                           "[material]\nmodel = standard-solid\nrho = 0.5\ntau = 1\n" /* 2-5 */
                           "[foundation]\ntype = winkler\nk_inf = 2.0\n"        /* 6-8 */
                           "[punch]\nshape = sphere\nR = 10\n"                  /* 9-11 */
                           "[protocol]\ntype = step-hold-retract\ndelta_max = 0.1\nt_hold = 1\n"
                           "V = 0.01\n"                                         /* 12-16 */
                           "[adhesion]\nlaw = slp\ndl_max = 0.05\n"            /* 17-19 */
                           "[output]\nn = 50\n";                                /* 20-21 */

/* Writes len bytes to a new temporary file named from prefix (which may hold any bytes but '/');
 * the path goes to buf. Returns 0 on success. */
static int write_bytes(char *buf, size_t n, const char *prefix, const char *data, size_t len) {
  const char *dir = getenv("TMPDIR");
  if (!dir || !*dir) dir = "/tmp";
  snprintf(buf, n, "%s/%sXXXXXX", dir, prefix);
  int fd = mkstemp(buf);
  if (fd < 0) return -1;
  int bad = write(fd, data, len) != (ssize_t)len;
  bad |= close(fd) != 0;
  return bad ? -1 : 0;
}

/* base with line 8 replaced by the len bytes at line8 (no line end). Returns a malloc'ed copy
 * and its length in *outlen. */
static char *with_line8(const char *line8, size_t len, const char *end, size_t *outlen) {
  const char *p = base;
  for (int i = 1; i < 8; i++) p = strchr(p, '\n') + 1;
  const char *q = strchr(p, '\n') + 1; /* start of line 9 */
  size_t a = (size_t)(p - base), b = strlen(q), e = strlen(end);
  char *s = malloc(a + len + e + b + 1);
  if (!s) return NULL;
  memcpy(s, base, a);
  memcpy(s + a, line8, len);
  memcpy(s + a + len, end, e);
  memcpy(s + a + len + e, q, b + 1);
  *outlen = a + len + e + b;
  return s;
}

/* 1 if msg is one line of printable text (no byte below 0x20, no 0x7F). */
static int printable_line(const char *msg) {
  for (const unsigned char *c = (const unsigned char *)msg; *c; c++)
    if (*c < 0x20 || *c == 0x7F) return 0;
  return 1;
}

/* Loads the bytes from a file named from prefix; status, and the message in err. */
static int load_bytes(const char *prefix, const char *data, size_t len, char *path, size_t pn,
                      char *err, size_t errlen) {
  setae_scene *s = NULL;
  if (write_bytes(path, pn, prefix, data, len) != 0) return -100;
  int rc = setae_scene_load(path, &s, err, errlen);
  unlink(path);
  if (rc == SETAE_OK) CHECK(s != NULL);
  else CHECK(s == NULL);
  setae_scene_free(&s);
  return rc;
}

typedef struct {
  const char *name;
  const char *line8; /* the bytes of line 8 */
  size_t len;
  const char *end;   /* its line end */
  int status;
  const char *want;  /* expected after "PATH:8: " */
} byte_case;

#define B(s) s, sizeof s - 1
static const byte_case cases[] = {
    /* a comment padded past the line limit behind a NUL byte: fgets + strlen saw a short line,
     * and the tail "k_inf = 2.0" was parsed as a key (the scene loaded) */
    {"NUL smuggles a key",
     B("# c\0xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx"
       "xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx"
       "xxxxxxxxxxxxxxxxxxxxxxxxxxxxk_inf = 2.0"),
     "\n", SETAE_ERR_PARSE, "NUL byte 0x00 at column 4"},
    /* a NUL byte hides the rest of a short line: "k_inf = 2.0\0junk" loaded as k_inf = 2 */
    {"NUL hides a tail", B("k_inf = 2.0\0 junk"), "\n", SETAE_ERR_PARSE,
     "NUL byte 0x00 at column 12"},
    {"control byte", B("k_inf = 2\x01"), "\n", SETAE_ERR_PARSE, "control byte 0x01 at column 10"},
    {"escape", B("k_inf = \x1b[2J2.0"), "\n", SETAE_ERR_PARSE, "control byte 0x1b at column 9"},
    {"DEL", B("k_inf\x7f = 2.0"), "\n", SETAE_ERR_PARSE, "control byte 0x7f at column 6"},
    {"form feed", B("\fk_inf = 2.0"), "\n", SETAE_ERR_PARSE, "control byte 0x0c at column 1"},
    /* a CR is a line end only before LF */
    {"lone CR", B("k_inf = 2.0\rR = 3"), "\n", SETAE_ERR_PARSE, "control byte 0x0d at column 12"},
    {"CR CR LF", B("k_inf = 2.0\r"), "\r\n", SETAE_ERR_PARSE, "control byte 0x0d at column 12"},
};

static void test_bytes(void) {
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    const byte_case *c = &cases[i];
    size_t len = 0;
    char *text = with_line8(c->line8, c->len, c->end, &len);
    char path[512], err[512], want[700];
    int rc = text ? load_bytes("setae_bytes_", text, len, path, sizeof path, err, sizeof err)
                  : -100;
    snprintf(want, sizeof want, "%s:8: ", path);
    int ok = rc == c->status && strstr(err, want) == err && strstr(err, c->want) != NULL &&
             printable_line(err);
    if (getenv("SETAE_TEST_VERBOSE")) printf("%s: %s\n", c->name, err);
    if (!ok) {
      fprintf(stderr, "case '%s': rc = %d (want %d), err = \"%s\", want \"%s...%s\"\n",
              c->name, rc, c->status, err, want, c->want);
      check_failures++;
    }
    free(text);
  }
}

/* Tabs, CR LF, a BOM and a last line without a line end are fine. */
static void test_allowed_bytes(void) {
  char path[512], err[512];
  size_t len = 0;
  char *text = with_line8(B("k_inf\t=\t2.0\t# tab"), "\r\n", &len);
  int rc = text ? load_bytes("setae_bytes_", text, len, path, sizeof path, err, sizeof err) : -100;
  if (rc) fprintf(stderr, "tabs: %s\n", err);
  CHECK(rc == SETAE_OK);
  free(text);
  const char *no_end = "[material]\nmodel = standard-solid\nrho = 0.5\ntau = 1\n[foundation]\n"
                       "type = winkler\nk_inf = 2\n[punch]\nshape = sphere\nR = 10\n[protocol]\n"
                       "type = step-hold-retract\ndelta_max = 0.1\nt_hold = 1\nV = 0.01\n"
                       "[adhesion]\nlaw = none\n[output]\nn = 50";
  rc = load_bytes("setae_bytes_", no_end, strlen(no_end), path, sizeof path, err, sizeof err);
  if (rc) fprintf(stderr, "no final line end: %s\n", err);
  CHECK(rc == SETAE_OK);
}

/* The line limit is SETAE_SCENE_LINE_MAX characters whatever the line end (LF or CR LF). */
static void test_line_limit(void) {
  char path[512], err[512], line[SETAE_SCENE_LINE_MAX + 2];
  const char *ends[] = {"\n", "\r\n"};
  for (int e = 0; e < 2; e++) {
    for (int extra = 0; extra <= 1; extra++) {
      int n = SETAE_SCENE_LINE_MAX + extra;
      snprintf(line, sizeof line, "k_inf = %0*.1f", n - 8, 2.0);
      CHECK((int)strlen(line) == n);
      size_t len = 0;
      char *text = with_line8(line, strlen(line), ends[e], &len);
      int rc = text ? load_bytes("setae_bytes_", text, len, path, sizeof path, err, sizeof err)
                    : -100;
      if (extra == 0) {
        if (rc) fprintf(stderr, "%d characters + %s: %s\n", n, e ? "CR LF" : "LF", err);
        CHECK(rc == SETAE_OK);
      } else {
        char want[64];
        snprintf(want, sizeof want, ":8: line too long: expected at most %d characters",
                 SETAE_SCENE_LINE_MAX);
        CHECK(rc == SETAE_ERR_PARSE && strstr(err, want) != NULL);
      }
      free(text);
    }
  }
}

/* Control bytes in the file name are escaped: the message stays one printable line. */
static void test_escaped_path(void) {
  char path[512], err[512];
  size_t len = 0;
  char *text = with_line8(B("k_inf = -1"), "\n", &len);
  int rc = text ? load_bytes("setae_\x1b[31m\n\t_", text, len, path, sizeof path, err,
                             sizeof err)
                : -100;
  CHECK(rc == SETAE_ERR_INVALID);
  CHECK(printable_line(err));
  CHECK(strstr(err, "setae_\\x1b[31m\\n\\t_") != NULL); /* setae_escape's forms */
  CHECK(strstr(err, ":8: [foundation] k_inf: ") != NULL);
  free(text);
}

int main(void) {
  test_bytes();
  test_allowed_bytes();
  test_line_limit();
  test_escaped_path();
  CHECK_DONE();
}
