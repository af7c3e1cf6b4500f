/* lines.h: private. The one line reader of every text input (scene files, material data, force
 * curves): one physical line at a time, byte by byte, from a FILE or from memory.
 *
 * A line is the bytes up to LF or CR LF (the line end is not part of it). Its bytes are text and
 * tabs: a NUL byte, any other control byte below 0x20, a CR not followed by LF and DEL (0x7F) are
 * refused with the line and column, never dropped, so nothing after a NUL can hide from strlen()
 * (fgets() would hand such a line to strlen() cut short, and a line longer than its buffer on
 * as two lines). A line longer than the caller's limit is refused, not split. */
#ifndef SETAE_LINES_H
#define SETAE_LINES_H

#include <stddef.h>
#include <stdio.h>

typedef struct {
  FILE *f; /* the source: a file, or (f NULL) the bytes mem[0..mem_len) */
  const unsigned char *mem;
  size_t mem_len, mem_pos;
  int lineno;    /* the physical line last read (or refused), 1-based; 0 before the first */
  int bad;       /* SETAE_LINES_BYTE: the refused byte */
  size_t column; /* SETAE_LINES_BYTE: its column (1-based) */
  int err_no;    /* SETAE_LINES_IO: errno of the read */
} setae_lines;

typedef enum {
  SETAE_LINES_END = 0,   /* no more lines (nothing read) */
  SETAE_LINES_OK = 1,    /* a line: buf holds it, NUL-terminated, without its line end */
  SETAE_LINES_BYTE = -1, /* a refused byte on line lineno (bad, column) */
  SETAE_LINES_LONG = -2, /* line lineno holds more than max characters; buf holds the first max */
  SETAE_LINES_IO = -3    /* a read error (err_no) */
} setae_lines_status;

/* A reader of the open file f (not closed by the reader). */
void setae_lines_file(setae_lines *r, FILE *f);
/* A reader of the len bytes at data (kept by the caller while the reader is used). */
void setae_lines_mem(setae_lines *r, const void *data, size_t len);
/* Reads the next line into buf, which holds max + 1 bytes; its length goes to *len (if len is not
 * NULL). After a failure the reader must not be used again. */
setae_lines_status setae_lines_next(setae_lines *r, char *buf, size_t max, size_t *len);
/* The message of a failure s of setae_lines_next (buf and max as given to it), without the
 * "FILE:LINE: " the caller puts in front, e.g. "expected text, tabs and a line end (LF or CR LF),
 * got NUL byte 0x00 at column 4". One printable line. Returns msg. */
const char *setae_lines_message(const setae_lines *r, setae_lines_status s, const char *buf,
                                size_t max, char *msg, size_t n);

/* The field [b, e) of a line with the blanks (spaces, tabs) around it trimmed, copied into out
 * (NUL-terminated): 1, or 0 when it is longer than outlen - 1. For the CSV readers' fields. */
int setae_lines_field(const char *b, const char *e, char *out, size_t outlen);

#endif
