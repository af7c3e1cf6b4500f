/* output_escape.c: echoing input safely (messages) and gnuplot string literals (scripts). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "setae/io.h"

/* Length of the valid UTF-8 sequence at s (1-4), or 0 if the bytes there are not one (overlong
 * forms, surrogates and values past U+10FFFF are not valid). *cp gets the code point. */
static size_t utf8_len(const unsigned char *s, unsigned long *cp) {
  unsigned char c = s[0];
  size_t n;
  unsigned long v, min;
  if (c < 0x80) {
    *cp = c;
    return 1;
  } else if (c >= 0xc2 && c <= 0xdf) {
    n = 2, v = c & 0x1fu, min = 0x80;
  } else if (c >= 0xe0 && c <= 0xef) {
    n = 3, v = c & 0x0fu, min = 0x800;
  } else if (c >= 0xf0 && c <= 0xf4) {
    n = 4, v = c & 0x07u, min = 0x10000;
  } else {
    return 0;
  }
  for (size_t k = 1; k < n; k++) {
    if ((s[k] & 0xc0u) != 0x80) return 0; /* also stops at the terminating NUL */
    v = (v << 6) | (s[k] & 0x3fu);
  }
  if (v < min || v > 0x10ffff || (v >= 0xd800 && v <= 0xdfff)) return 0;
  *cp = v;
  return n;
}

/* The text that stands for the character at s, in piece (at most 16 bytes: 4 per escaped byte), with its length in
 * *len; returns the number of bytes of s it stands for. */
static size_t piece_at(const unsigned char *s, char piece[16], size_t *len) {
  unsigned long cp;
  size_t n = utf8_len(s, &cp);
  if (n && cp >= 0x20 && cp != 0x7f && !(cp >= 0x80 && cp <= 0x9f)) {
    memcpy(piece, s, n);
    *len = n;
    return n;
  }
  /* one escape per byte: a C1 control (2 bytes) shows both, so nothing is hidden */
  size_t nb = n ? n : 1, o = 0;
  for (size_t k = 0; k < nb; k++) {
    unsigned char c = s[k];
    const char *e = c == '\n' ? "\\n" : c == '\t' ? "\\t" : c == '\r' ? "\\r" : NULL;
    if (e) {
      memcpy(piece + o, e, 2);
      o += 2;
    } else {
      static const char hex[] = "0123456789abcdef";
      piece[o++] = '\\';
      piece[o++] = 'x';
      piece[o++] = hex[c >> 4];
      piece[o++] = hex[c & 15];
    }
  }
  *len = o;
  return nb;
}

/* See setae/io.h. */
const char *setae_escape(char *buf, size_t buflen, const char *text) {
  if (!buf || buflen == 0) return buf;
  if (!text) text = "(null)";
  char piece[16];
  size_t len, total = 0;
  for (const unsigned char *s = (const unsigned char *)text; *s;) {
    s += piece_at(s, piece, &len);
    total += len;
  }
  /* all of it, or as many whole pieces as leave room for "..." and the NUL */
  const size_t room = total < buflen ? total : buflen > 4 ? buflen - 4 : 0;
  size_t o = 0;
  for (const unsigned char *s = (const unsigned char *)text; *s;) {
    size_t n = piece_at(s, piece, &len);
    if (o + len > room) break;
    memcpy(buf + o, piece, len);
    o += len;
    s += n;
  }
  if (total >= buflen && buflen > 4) {
    memcpy(buf + o, "...", 3);
    o += 3;
  }
  buf[o] = '\0';
  return buf;
}

/* See setae/io.h. */
int setae_gnuplot_string(FILE *f, const char *text) {
  int control = 0;
  for (const unsigned char *s = (const unsigned char *)text; *s; s++)
    if (*s < 0x20 || *s == 0x7f) control = 1;
  if (!control) {
    if (fputc('\'', f) == EOF) return EOF;
    for (const char *s = text; *s; s++) {
      if (*s == '\'' && fputc('\'', f) == EOF) return EOF;
      if (fputc(*s, f) == EOF) return EOF;
    }
    return fputc('\'', f) == EOF ? EOF : 0;
  }
  if (fputc('"', f) == EOF) return EOF;
  for (const unsigned char *s = (const unsigned char *)text; *s; s++) {
    unsigned char c = *s;
    int plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                (c != '\0' && strchr(" ._,/+-", c) != NULL);
    if (plain ? fputc(c, f) == EOF : fprintf(f, "\\%03o", c) < 0) return EOF;
  }
  return fputc('"', f) == EOF ? EOF : 0;
}

/* See setae/io.h. */
int setae_gnuplot_path(FILE *f, const char *path) {
  if (path[0] == '/') return setae_gnuplot_string(f, path);
  size_t n = strlen(path);
  char *p = malloc(n + 3);
  if (!p) return EOF;
  memcpy(p, "./", 2);
  memcpy(p + 2, path, n + 1);
  int st = setae_gnuplot_string(f, p);
  free(p);
  return st;
}
