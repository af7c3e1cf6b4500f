/* test_fit_data_bytes.c: the two CSV readers of fitting, material data (setae_fit_data_load,
 * `setae material fit`) and force curves (setae_fit_curve_read, `setae fit`), on the bytes of a
 * line. A NUL byte must not hide data: the issue-18 reproducers (a '#' comment holding a NUL,
 * padding past the old fgets() buffer and then a data row, which was read as a 44th point where
 * 43 are visible; a NUL after a value, whose tail was cut off silently) and a NUL inserted at
 * every position of an accepted file are each refused with FILE:LINE and the byte's column. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "setae/error.h"
#include "setae/fit.h"

/* Writes the n bytes d to a new temporary file; its path goes to path (64 bytes). */
static int write_bytes(char *path, const char *d, size_t n) {
  const char *dir = getenv("TMPDIR");
  if (!dir || !*dir || strlen(dir) > 40) dir = "/tmp";
  snprintf(path, 64, "%s/setae_fitbytes_XXXXXX", dir);
  int fd = mkstemp(path);
  if (fd < 0) return -1;
  int bad = write(fd, d, n) != (ssize_t)n;
  bad |= close(fd) != 0;
  return bad ? -1 : 0;
}

typedef enum { DATA, CURVE } reader;

/* Loads the n bytes d with reader k: status, points in *npts, message in err. */
static int load(reader k, const char *d, size_t n, size_t *npts, char *path, char *err,
                size_t errlen) {
  err[0] = '\0';
  *npts = 0;
  if (write_bytes(path, d, n) != 0) return -100;
  int st;
  if (k == DATA) {
    setae_fit_data fd;
    st = setae_fit_data_load(path, NULL, &fd, err, errlen);
    if (st == SETAE_OK) *npts = fd.n, setae_fit_data_clear(&fd);
  } else {
    setae_curve c;
    st = setae_fit_curve_read(path, &c, err, errlen);
    if (st == SETAE_OK) *npts = c.n, setae_curve_free(&c);
  }
  unlink(path);
  return st;
}

/* 1 if err starts with "PATH:LINE: " and holds want */
static int names(const char *err, const char *path, int line, const char *want) {
  char head[128];
  snprintf(head, sizeof head, "%s:%d: ", path, line);
  int ok = strncmp(err, head, strlen(head)) == 0 && strstr(err, want) != NULL;
  if (!ok) fprintf(stderr, "  got '%s', want '%s...%s'\n", err, head, want);
  return ok;
}

/* A header and 43 rows, then a '#' comment line "# note", a NUL byte, `pad` blanks and a data
 * row "44,..." with no line end between them: the row sits on the comment's line. In a text
 * viewer the file has 43 data rows. */
static char *hidden_row(reader k, size_t pad, size_t *len, int *comment_line) {
  size_t cap = 64 * 50 + pad + 64, n = 0;
  char *s = malloc(cap);
  if (!s) return NULL;
  n += (size_t)snprintf(s + n, cap - n, k == DATA ? "t,E\n" : "t,Q\n");
  for (int i = 1; i <= 43; i++) n += (size_t)snprintf(s + n, cap - n, "%d,%g\n", i, 100.0 / i);
  *comment_line = 45;
  memcpy(s + n, "# note", 6);
  n += 6;
  s[n++] = '\0';
  memset(s + n, ' ', pad);
  n += pad;
  n += (size_t)snprintf(s + n, cap - n, "44,%g\n", 100.0 / 44);
  *len = n;
  return s;
}

static void reproducers(reader k) {
  const char *what = k == DATA ? "material data" : "force curve";
  char path[64], err[1024];
  size_t npts = 0;
  /* the visible file loads with its 43 rows */
  size_t len = 0;
  int cline = 0;
  char *s = hidden_row(k, 0, &len, &cline);
  CHECK(s != NULL);
  if (!s) return;
  char *nul = memchr(s, '\0', len);
  int st = load(k, s, (size_t)(nul - s), &npts, path, err, sizeof err); /* up to "# note" */
  CHECK(st == SETAE_OK && npts == 43);
  free(s);
  /* padding past the old line buffers (fit data 4096 bytes, curves 514) and beyond */
  const size_t pads[] = {0, 600, 4100, 5000, 9000};
  for (size_t i = 0; i < sizeof pads / sizeof *pads; i++) {
    s = hidden_row(k, pads[i], &len, &cline);
    if (!s) continue;
    st = load(k, s, len, &npts, path, err, sizeof err);
    fprintf(stderr, "%s, NUL in a comment, %zu blanks, a row: status %d, %zu points: %s\n", what,
            pads[i], st, npts, err);
    CHECK(st == SETAE_ERR_PARSE && npts == 0);
    CHECK(names(err, path, cline, "NUL byte 0x00 at column 7"));
    free(s);
  }
  /* a NUL after a value: "2,9" shown as "2,9 00" (or "2,900") was read as 9 */
  static const char tail_data[] = "t,E\n1,10\n2,9\0 00\n3,8\n";
  static const char tail_curve[] = "t,Q\n1,10\n2,9\0 00\n3,8\n";
  const char *t = k == DATA ? tail_data : tail_curve;
  st = load(k, t, sizeof tail_data - 1, &npts, path, err, sizeof err);
  CHECK(st == SETAE_ERR_PARSE && npts == 0);
  CHECK(names(err, path, 3, "NUL byte 0x00 at column 4"));
  /* a NUL as the last byte of the file (no line end after it) */
  static const char last_data[] = "t,E\n1,10\n2,9\0";
  static const char last_curve[] = "t,Q\n1,10\n2,9\0";
  st = load(k, k == DATA ? last_data : last_curve, sizeof last_data - 1, &npts, path, err,
            sizeof err);
  CHECK(st == SETAE_ERR_PARSE && names(err, path, 3, "NUL byte 0x00 at column 4"));
  /* other refused bytes: a control byte in a comment, DEL after a value, a lone CR */
  static const char *const others[][2] = {
      {"t,E\n# a\x01 comment\n1,10\n2,9\n", "control byte 0x01 at column 4"},
      {"t,E\n1,10\n2,9\x7f\n", "control byte 0x7f at column 4"},
      {"t,E\n1,10\r2,9\n", "control byte 0x0d at column 5"},
  };
  for (size_t i = 0; i < sizeof others / sizeof *others; i++) {
    char b[64];
    snprintf(b, sizeof b, "%s", others[i][0]);
    if (k == CURVE) b[2] = 'Q';
    st = load(k, b, strlen(b), &npts, path, err, sizeof err);
    CHECK(st == SETAE_ERR_PARSE && names(err, path, i == 0 ? 2 : i == 1 ? 3 : 2, others[i][1]));
  }
  /* CR LF line ends stay accepted */
  static const char crlf[] = "t,E\r\n1,10\r\n2,9\r\n";
  char b[64];
  snprintf(b, sizeof b, "%s", crlf);
  if (k == CURVE) b[2] = 'Q';
  CHECK(load(k, b, strlen(b), &npts, path, err, sizeof err) == SETAE_OK && npts == 2);
}

/* The property: a NUL inserted at any position of an accepted file makes it refused, naming the
 * line it sits on. */
static void nul_everywhere(reader k) {
  const char *base = k == DATA ? "\xef\xbb\xbft,E[kPa]\r\n# c,1\n\n  1, 10\n2,9 \n3,8"
                               : "\xef\xbb\xbft,Q,sigma\r\n# c,1\n\n  1, 10,1\n2,9,1 \n3,8,1";
  size_t n = strlen(base), npts = 0;
  char path[64], err[1024], buf[128];
  CHECK(load(k, base, n, &npts, path, err, sizeof err) == SETAE_OK && npts == 3);
  int fails = 0;
  for (size_t at = 0; at <= n; at++) {
    memcpy(buf, base, at);
    buf[at] = '\0';
    memcpy(buf + at + 1, base + at, n - at);
    int line = 1;
    for (size_t i = 0; i < at; i++) line += base[i] == '\n';
    int st = load(k, buf, n + 1, &npts, path, err, sizeof err);
    /* between CR and LF the CR is the refused byte (it no longer ends the line) */
    const char *want = at > 0 && base[at - 1] == '\r' ? "control byte 0x0d" : "NUL byte 0x00";
    if (st != SETAE_ERR_PARSE || !names(err, path, line, want)) {
      fprintf(stderr, "  NUL at byte %zu: status %d, %zu points\n", at, st, npts);
      fails++;
    }
  }
  CHECK(fails == 0);
}

int main(void) {
  reproducers(DATA);
  reproducers(CURVE);
  nul_everywhere(DATA);
  nul_everywhere(CURVE);
  CHECK_DONE();
}
