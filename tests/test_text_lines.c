/* test_text_lines.c: the one line reader of the text inputs (src/lib/util/lines.h), from memory
 * and from a file: line ends (LF, CR LF, none at the end), a NUL or control byte refused with its
 * line and column wherever it sits (first column, after a value, in a comment, at the limit), the
 * line limit (max characters fit, max + 1 do not, and the line is not split), and one-line
 * messages. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "util/lines.h"

/* A reader of the n bytes d: from memory (file 0) or from a temporary file (file 1; *fp). */
static void open_reader(setae_lines *r, const char *d, size_t n, int file, FILE **fp) {
  *fp = NULL;
  if (!file) {
    setae_lines_mem(r, d, n);
    return;
  }
  *fp = tmpfile();
  CHECK(*fp != NULL);
  if (!*fp) {
    setae_lines_mem(r, "", 0);
    return;
  }
  CHECK(fwrite(d, 1, n, *fp) == n);
  rewind(*fp);
  setae_lines_file(r, *fp);
}

/* Reads the lines of d (limit max) and checks them against want[] (NULL-terminated), then the
 * final status `last` (END, or a failure on line `line` at `column`). */
static void expect(const char *what, const char *d, size_t n, size_t max, const char *const want[],
                   setae_lines_status last, int line, size_t column, const char *msg_part) {
  for (int file = 0; file < 2; file++) {
    setae_lines r;
    FILE *fp;
    open_reader(&r, d, n, file, &fp);
    char buf[64];
    size_t len = 0;
    int k = 0;
    setae_lines_status s;
    while ((s = setae_lines_next(&r, buf, max, &len)) == SETAE_LINES_OK) {
      int ok = want[k] && len == strlen(want[k]) && strcmp(buf, want[k]) == 0;
      if (!ok) fprintf(stderr, "%s (%s): line %d is '%s'\n", what, file ? "file" : "mem", k + 1, buf);
      CHECK(ok);
      if (want[k]) k++;
    }
    if (want[k] || s != last)
      fprintf(stderr, "%s (%s): %d lines, status %d\n", what, file ? "file" : "mem", k, (int)s);
    CHECK(want[k] == NULL && s == last);
    if (last != SETAE_LINES_END) {
      CHECK(r.lineno == line);
      if (last == SETAE_LINES_BYTE) CHECK(r.column == column);
      char msg[256];
      setae_lines_message(&r, s, buf, max, msg, sizeof msg);
      int ok = strstr(msg, msg_part) != NULL;
      for (const char *c = msg; *c; c++) ok &= (unsigned char)*c >= 0x20 && *c != 0x7f;
      if (!ok) fprintf(stderr, "%s: message '%s', want '%s'\n", what, msg, msg_part);
      CHECK(ok);
    } else {
      CHECK(setae_lines_next(&r, buf, max, &len) == SETAE_LINES_END); /* stays at the end */
    }
    if (fp) fclose(fp);
  }
}

#define B(s) s, sizeof s - 1

int main(void) {
  static const char *const two[] = {"a = 1", "b\t= 2", NULL};
  static const char *const three[] = {"a = 1", "", "b", NULL};
  static const char *const one[] = {"a = 1", NULL};
  static const char *const none[] = {NULL};
  expect("LF", B("a = 1\nb\t= 2\n"), 32, two, SETAE_LINES_END, 0, 0, "");
  expect("CR LF, no end", B("a = 1\r\nb\t= 2"), 32, two, SETAE_LINES_END, 0, 0, "");
  expect("blank lines", B("a = 1\n\r\nb"), 32, three, SETAE_LINES_END, 0, 0, "");
  expect("empty", "", 0, 32, none, SETAE_LINES_END, 0, 0, "");
  /* NUL bytes: after a value, in a comment before padding and a row, at the start, at the end */
  expect("NUL after a value", B("a = 1\nb = 2\0 00\n"), 32, one, SETAE_LINES_BYTE, 2, 6,
         "got NUL byte 0x00 at column 6");
  expect("NUL in a comment", B("a = 1\n# c\0          1,2\n3,4\n"), 32, one, SETAE_LINES_BYTE, 2,
         4, "got NUL byte 0x00 at column 4");
  expect("NUL first", B("\0a = 1\n"), 32, none, SETAE_LINES_BYTE, 1, 1, "NUL byte 0x00 at column 1");
  expect("NUL last", B("a = 1\n\0"), 32, one, SETAE_LINES_BYTE, 2, 1, "NUL byte 0x00 at column 1");
  /* control bytes; tab is text; CR only before LF */
  expect("SOH", B("a = 1\x01\n"), 32, none, SETAE_LINES_BYTE, 1, 6, "control byte 0x01 at column 6");
  expect("ESC", B("a = \x1b[2J\n"), 32, none, SETAE_LINES_BYTE, 1, 5, "control byte 0x1b");
  expect("DEL", B("a\x7f = 1\n"), 32, none, SETAE_LINES_BYTE, 1, 2, "control byte 0x7f at column 2");
  expect("lone CR", B("a = 1\rb = 2\n"), 32, none, SETAE_LINES_BYTE, 1, 6, "control byte 0x0d");
  expect("CR CR LF", B("a = 1\r\r\n"), 32, none, SETAE_LINES_BYTE, 1, 6, "control byte 0x0d");
  expect("CR at the end", B("a = 1\n\r"), 32, one, SETAE_LINES_BYTE, 2, 1, "control byte 0x0d");
  /* the limit: 5 characters fit, 6 do not (refused, not split); a bad byte at column max + 1 is
   * reported as that byte */
  expect("at the limit", B("a = 1\n"), 5, one, SETAE_LINES_END, 0, 0, "");
  expect("over the limit", B("a = 1\nb = 22\nc\n"), 5, one, SETAE_LINES_LONG, 2, 0,
         "line too long: expected at most 5 characters, got 'b = 2...'");
  expect("over, no end", B("a = 12"), 5, none, SETAE_LINES_LONG, 1, 0, "at most 5 characters");
  expect("NUL at max + 1", B("a = 1\0\n"), 5, none, SETAE_LINES_BYTE, 1, 6, "NUL byte 0x00");
  expect("tab in a long line", B("\ta\tb\tc\t\n"), 5, none, SETAE_LINES_LONG, 1, 0, "'a\\tb\\t...'");
  CHECK_DONE();
}
