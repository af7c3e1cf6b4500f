/* fuzz_lines.c: libFuzzer target for the one line reader of every text input (util/lines.h) and
 * the three readers that use it: scene files (setae_scene_load_mem), material data
 * (setae_fit_data_load) and force curves (setae_fit_curve_read). The property: no byte may hide
 * data. Each input is checked three ways:
 *  1. the line reader alone (a line limit taken from the input's hash): every line it hands on is
 *     exactly the input's bytes up to the line end, with no NUL inside; a refusal names the line
 *     and column of a byte that really is refused (NUL, a control byte other than tab, a CR not
 *     before LF, DEL) or a line that really is too long; its message is one printable line;
 *  2. an input a loader accepts holds no refused byte, and the data readers' point counts equal
 *     the rows a reader of the text sees (lines neither blank nor '#' comments, less the header);
 *  3. the input with one refused byte inserted (position and byte from the hash) is refused by
 *     every loader that accepted the input, with "FILE:LINE:" of the inserted byte's line and
 *     the refused byte named -- never dropped, cut off or read past. */
#define _POSIX_C_SOURCE 200809L
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "setae/error.h"
#include "setae/fit.h"
#include "setae/io.h"
#include "setae/scene.h"
#include "io/scene_load.h"
#include "util/lines.h"

static void must(int ok, const char *what) {
  if (!ok) {
    fprintf(stderr, "fuzz_lines: %s\n", what);
    abort();
  }
}

static uint64_t fnv1a(const uint8_t *d, size_t n) {
  uint64_t h = 1469598103934665603ull;
  for (size_t i = 0; i < n; i++) h = (h ^ d[i]) * 1099511628211ull;
  return h;
}

/* 1 if the byte at d[i] (of n) is one the reader refuses */
static int refused_at(const uint8_t *d, size_t n, size_t i) {
  uint8_t c = d[i];
  if (c == '\r') return !(i + 1 < n && d[i + 1] == '\n');
  if (c == '\n' || c == '\t') return 0;
  return c < 0x20 || c == 0x7F;
}

static int printable_line(const char *m) {
  for (const unsigned char *c = (const unsigned char *)m; *c; c++)
    if (*c < 0x20 || *c == 0x7F) return 0;
  return 1;
}

/* 1. The reader against the bytes, position by position. */
static void check_reader(const uint8_t *d, size_t n, size_t max) {
  setae_lines r;
  setae_lines_mem(&r, d, n);
  char *buf = malloc(max + 1);
  if (!buf) return;
  size_t pos = 0;
  int line = 0;
  for (;;) {
    size_t len = 12345;
    setae_lines_status s = setae_lines_next(&r, buf, max, &len);
    if (s == SETAE_LINES_END) {
      must(pos == n && r.lineno == line, "end before the end of the bytes");
      break;
    }
    line++;
    must(r.lineno == line, "line number");
    if (s == SETAE_LINES_OK) {
      must(len <= max && strlen(buf) == len, "a line with a NUL inside or over its limit");
      must(memcmp(buf, d + pos, len) == 0, "a line that is not the input's bytes");
      for (size_t i = 0; i < len; i++) must(!refused_at(d, n, pos + i), "a refused byte passed");
      pos += len;
      if (pos < n && d[pos] == '\r') pos++;
      must(pos == n || d[pos] == '\n', "a line that does not end at a line end");
      if (pos < n) pos++;
      continue;
    }
    char msg[512];
    setae_lines_message(&r, s, buf, max, msg, sizeof msg);
    must(msg[0] && printable_line(msg), "message not one printable line");
    if (s == SETAE_LINES_BYTE) {
      size_t at = pos + r.column - 1;
      must(r.column >= 1 && r.column <= max + 1 && at < n, "refused byte outside the line");
      must(d[at] == (uint8_t)r.bad && refused_at(d, n, at), "refused a byte that is allowed");
      for (size_t i = pos; i < at; i++) must(d[i] != '\n' && !refused_at(d, n, i), "not first");
      must(strstr(msg, "byte 0x") != NULL, "message does not name the byte");
    } else {
      must(s == SETAE_LINES_LONG, "read error on memory");
      must(pos + max < n, "too long a line that fits");
      for (size_t i = pos; i <= pos + max; i++)
        must(d[i] != '\n' && !refused_at(d, n, i), "too long, but a line end or bad byte first");
      must(strlen(buf) == max && memcmp(buf, d + pos, max) == 0, "too long: not the head");
    }
    break;
  }
  free(buf);
}

/* The data rows a reader of the text sees in d: lines (LF; a CR before it dropped) that hold more
 * than blanks and do not start with '#' after them (a UTF-8 byte-order mark on line 1 skipped),
 * less the header line. Only meaningful for bytes the reader accepts. */
static size_t visible_rows(const uint8_t *d, size_t n) {
  size_t rows = 0, pos = 0;
  int line = 0;
  while (pos < n) {
    line++;
    size_t e = pos;
    while (e < n && d[e] != '\n') e++;
    size_t b = pos;
    if (line == 1 && e - b >= 3 && !memcmp(d + b, "\xef\xbb\xbf", 3)) b += 3;
    while (b < e && (d[b] == ' ' || d[b] == '\t' || d[b] == '\r')) b++;
    if (b < e && d[b] != '#') rows++;
    pos = e + 1;
  }
  return rows ? rows - 1 : 0;
}

static int write_file(char *path, const uint8_t *d, size_t n) {
  int fd = mkstemp(path);
  if (fd < 0) return -1;
  size_t off = 0;
  while (off < n) {
    ssize_t w = write(fd, d + off, n - off);
    if (w <= 0) break;
    off += (size_t)w;
  }
  close(fd);
  return off == n ? 0 : -1;
}

/* status of each loader on the n bytes d; the messages in err[3], point counts in pts[2] */
enum { L_SCENE, L_DATA, L_CURVE, L_COUNT };
static void load_all(const uint8_t *d, size_t n, int rc[L_COUNT], char err[L_COUNT][512],
                     size_t pts[2], char *path, size_t pathlen) {
  setae_scene *sc = NULL;
  err[L_SCENE][0] = '\0';
  rc[L_SCENE] = setae_scene_load_mem("fuzz.ini", d, n, &sc, err[L_SCENE], 512);
  setae_scene_free(&sc);
  snprintf(path, pathlen, "/tmp/setae_fuzz_lines_XXXXXX");
  if (write_file(path, d, n) != 0) {
    unlink(path);
    rc[L_DATA] = rc[L_CURVE] = -1000;
    return;
  }
  setae_fit_data fd;
  memset(&fd, 0, sizeof fd);
  err[L_DATA][0] = '\0';
  rc[L_DATA] = setae_fit_data_load(path, NULL, &fd, err[L_DATA], 512);
  pts[0] = fd.n;
  setae_fit_data_clear(&fd);
  setae_curve cq;
  err[L_CURVE][0] = '\0';
  rc[L_CURVE] = setae_fit_curve_read(path, &cq, err[L_CURVE], 512);
  pts[1] = cq.n;
  setae_curve_free(&cq);
  unlink(path);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const uint64_t h = fnv1a(data, size);
  static const size_t limits[] = {1, 2, 7, 64, 199, 512, 4094};
  check_reader(data, size, limits[h % 7]);

  /* 2. what the loaders accept */
  int rc[L_COUNT];
  char err[L_COUNT][512], path[64];
  size_t pts[2] = {0, 0};
  load_all(data, size, rc, err, pts, path, sizeof path);
  if (rc[L_DATA] == -1000) return 0; /* no scratch file */
  int any_bad = 0;
  for (size_t i = 0; i < size; i++) any_bad |= refused_at(data, size, i);
  for (int k = 0; k < L_COUNT; k++) {
    if (rc[k] == SETAE_OK) must(!any_bad, "an input with a refused byte was accepted");
    else must(err[k][0] && printable_line(err[k]), "refusal without a one-line message");
  }
  const size_t rows = visible_rows(data, size);
  if (rc[L_DATA] == SETAE_OK) must(pts[0] == rows, "material data: points != visible rows");
  /* issue 21: an exact duplicate row of a curve is one point, so a curve may hold fewer */
  if (rc[L_CURVE] == SETAE_OK) must(pts[1] >= 1 && pts[1] <= rows, "curve: points > visible rows");
  if (rc[L_SCENE] != SETAE_OK && rc[L_DATA] != SETAE_OK && rc[L_CURVE] != SETAE_OK) return 0;

  /* 3. one refused byte inserted into an accepted input */
  static const uint8_t bad[] = {0x00, 0x00, 0x01, 0x1b, 0x7f, 0x0c, 0x0b};
  const size_t at = (size_t)((h >> 8) % (size + 1));
  const uint8_t b = bad[(h >> 40) % sizeof bad];
  uint8_t *m = malloc(size + 1);
  if (!m) return 0;
  memcpy(m, data, at);
  m[at] = b;
  memcpy(m + at + 1, data + at, size - at);
  int line = 1;
  for (size_t i = 0; i < at; i++) line += data[i] == '\n';
  int rc2[L_COUNT];
  char err2[L_COUNT][512], path2[64];
  size_t pts2[2];
  load_all(m, size + 1, rc2, err2, pts2, path2, sizeof path2);
  free(m);
  if (rc2[L_DATA] == -1000) return 0;
  for (int k = 0; k < L_COUNT; k++) {
    if (rc[k] != SETAE_OK) continue;
    char want[128];
    snprintf(want, sizeof want, "%s:%d: ", k == L_SCENE ? "fuzz.ini" : path2, line);
    must(rc2[k] == SETAE_ERR_PARSE, "an inserted refused byte was accepted");
    must(strncmp(err2[k], want, strlen(want)) == 0, "refusal does not name the byte's line");
    must(strstr(err2[k], "byte 0x") != NULL, "refusal does not name the byte");
  }
  return 0;
}
