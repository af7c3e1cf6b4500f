/* lines.c: the one byte-exact line reader of the text inputs (lines.h). */
#include "util/lines.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "setae/io.h"

void setae_lines_file(setae_lines *r, FILE *f) {
  memset(r, 0, sizeof *r);
  r->f = f;
}

void setae_lines_mem(setae_lines *r, const void *data, size_t len) {
  memset(r, 0, sizeof *r);
  r->mem = data;
  r->mem_len = data ? len : 0;
}

/* Next byte of the source, or EOF. */
static int src_getc(setae_lines *r) {
  if (r->f) return getc(r->f);
  return r->mem_pos < r->mem_len ? r->mem[r->mem_pos++] : EOF;
}

/* Consumes the next byte if it is c; returns 1 if it was. */
static int src_accept(setae_lines *r, int c) {
  if (r->f) {
    int d = getc(r->f);
    if (d == c) return 1;
    if (d != EOF) ungetc(d, r->f);
    return 0;
  }
  if (r->mem_pos < r->mem_len && r->mem[r->mem_pos] == c) {
    r->mem_pos++;
    return 1;
  }
  return 0;
}

/* See lines.h. Every byte is looked at before it is stored: the byte test comes before the length
 * test, so a refused byte at column max + 1 is reported as that byte. */
setae_lines_status setae_lines_next(setae_lines *r, char *buf, size_t max, size_t *len) {
  size_t n = 0;
  int started = 0;
  if (len) *len = 0;
  errno = 0;
  for (;;) {
    int c = src_getc(r);
    if (c == EOF) {
      if (r->f && ferror(r->f)) {
        r->err_no = errno ? errno : EIO;
        buf[n] = '\0';
        return SETAE_LINES_IO;
      }
      if (!started) {
        buf[0] = '\0';
        return SETAE_LINES_END;
      }
      break;
    }
    if (!started) {
      started = 1;
      r->lineno++;
    }
    if (c == '\n' || (c == '\r' && src_accept(r, '\n'))) break;
    if (c < 0x20 ? c != '\t' : c == 0x7F) {
      r->bad = c;
      r->column = n + 1;
      buf[n] = '\0';
      return SETAE_LINES_BYTE;
    }
    if (n == max) {
      buf[n] = '\0';
      return SETAE_LINES_LONG;
    }
    buf[n++] = (char)c;
  }
  buf[n] = '\0';
  if (len) *len = n;
  return SETAE_LINES_OK;
}

const char *setae_lines_message(const setae_lines *r, setae_lines_status s, const char *buf,
                                size_t max, char *msg, size_t n) {
  if (!msg || n == 0) return msg;
  switch (s) {
  case SETAE_LINES_BYTE:
    snprintf(msg, n,
             "expected text, tabs and a line end (LF or CR LF), got %s byte 0x%02x at column %zu",
             r->bad == 0 ? "NUL" : "control", (unsigned)r->bad, r->column);
    break;
  case SETAE_LINES_LONG: {
    char head[48], shown[200];
    const char *b = buf;
    while (*b == ' ' || *b == '\t') b++;
    snprintf(head, sizeof head, "%s", b);
    snprintf(msg, n, "line too long: expected at most %zu characters, got '%s...'", max,
             setae_escape(shown, sizeof shown, head));
    break;
  }
  case SETAE_LINES_IO: snprintf(msg, n, "cannot read: %s", strerror(r->err_no)); break;
  case SETAE_LINES_END:
  case SETAE_LINES_OK: msg[0] = '\0'; break;
  }
  return msg;
}

int setae_lines_field(const char *b, const char *e, char *out, size_t outlen) {
  while (b < e && (*b == ' ' || *b == '\t')) b++;
  while (e > b && (e[-1] == ' ' || e[-1] == '\t')) e--;
  if ((size_t)(e - b) >= outlen) return 0;
  memcpy(out, b, (size_t)(e - b));
  out[e - b] = 0;
  return 1;
}
