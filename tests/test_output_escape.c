/* test_output_escape.c: echoed input is escaped (one line, no terminal control), and names go
 * into gnuplot scripts as literals that gnuplot reads back exactly and never runs. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "setae/io.h"

static int escapes_as(const char *in, const char *want) {
  char b[256];
  const char *got = setae_escape(b, sizeof b, in);
  if (got != b || strcmp(b, want)) {
    fprintf(stderr, "setae_escape: got '%s', want '%s'\n", b, want);
    return 0;
  }
  return 1;
}

/* what setae_gnuplot_string (path = 0) or setae_gnuplot_path (1) writes for text */
static char *literal(const char *text, int path) {
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  if (!f) return NULL;
  int st = path ? setae_gnuplot_path(f, text) : setae_gnuplot_string(f, text);
  if (fclose(f) != 0 || st != 0) {
    free(buf);
    return NULL;
  }
  return buf;
}

static int quotes_as(const char *in, int path, const char *want) {
  char *got = literal(in, path);
  int ok = got && !strcmp(got, want);
  if (!ok) fprintf(stderr, "gnuplot literal of '%s': got %s, want %s\n", in, got ? got : "NULL", want);
  free(got);
  return ok;
}

int main(void) {
  /* control bytes: one escape each, so a message stays one line */
  CHECK(escapes_as("plain name.ini", "plain name.ini"));
  CHECK(escapes_as("a\nb", "a\\nb"));
  CHECK(escapes_as("a\r\tb", "a\\r\\tb"));
  CHECK(escapes_as("\x1b[31mred", "\\x1b[31mred"));
  CHECK(escapes_as("del\x7f", "del\\x7f"));
  CHECK(escapes_as("\x01", "\\x01"));
  /* valid UTF-8 stays readable; C1 controls (8-bit CSI) and invalid bytes are escaped */
  CHECK(escapes_as("caf\xc3\xa9 \xe2\x82\xac", "caf\xc3\xa9 \xe2\x82\xac"));
  CHECK(escapes_as("\xc2\x9b" "2J", "\\xc2\\x9b2J"));
  CHECK(escapes_as("\x9b" "2J", "\\x9b2J"));
  CHECK(escapes_as("\xff\xfe", "\\xff\\xfe"));
  CHECK(escapes_as("\xc3", "\\xc3"));             /* cut sequence at the end */
  CHECK(escapes_as("\xc0\xaf", "\\xc0\\xaf"));     /* overlong '/' */
  CHECK(escapes_as("\xed\xa0\x80", "\\xed\\xa0\\x80")); /* surrogate */
  /* backslashes are kept, so an escaped message is not escaped twice */
  CHECK(escapes_as("a\\nb \\x1b", "a\\nb \\x1b"));
  CHECK(escapes_as(NULL, "(null)"));
  /* cut with "..." and never past the buffer, never inside an escape */
  char small[12];
  memset(small, 'Z', sizeof small);
  setae_escape(small, 10, "abcdefghijklmnop");
  CHECK(!strcmp(small, "abcdef..."));
  CHECK(small[10] == 'Z' && small[11] == 'Z');
  setae_escape(small, 10, "ab\n\n\n\n");
  CHECK(!strcmp(small, "ab\\n\\n..."));
  setae_escape(small, 10, "abcdefghi"); /* fits exactly: 9 bytes and the NUL */
  CHECK(!strcmp(small, "abcdefghi"));

  /* gnuplot: single quotes, ' doubled; no substitution happens inside them */
  CHECK(quotes_as("plain", 0, "'plain'"));
  CHECK(quotes_as("s';touch INJECTED;'.ini", 0, "'s'';touch INJECTED;''.ini'"));
  CHECK(quotes_as("a\"b $HOME `id` @x \\", 0, "'a\"b $HOME `id` @x \\'"));
  CHECK(quotes_as("", 0, "''"));
  /* a control byte cannot sit in single quotes: double quotes with octal escapes for all but
   * plain bytes, so that no backquote (which gnuplot runs even inside double quotes) is left */
  CHECK(quotes_as("a\nb", 0, "\"a\\012b\""));
  CHECK(quotes_as("x\n`touch BQ`'\"$", 0, "\"x\\012\\140touch BQ\\140\\047\\042\\044\""));
  /* file names: relative ones get "./" so that '<cmd', '|cmd', '-', '+' are plain files */
  CHECK(quotes_as("out/a.csv", 1, "'./out/a.csv'"));
  CHECK(quotes_as("/abs/a.csv", 1, "'/abs/a.csv'"));
  CHECK(quotes_as("<touch X", 1, "'./<touch X'"));
  CHECK(quotes_as("|cat", 1, "'./|cat'"));
  CHECK(quotes_as("-", 1, "'./-'"));
  CHECK(quotes_as("d\n/x", 1, "\"./d\\012/x\""));
  CHECK_DONE();
}
