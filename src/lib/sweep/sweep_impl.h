/* sweep_impl.h: private layout of setae_sweep (src/lib/sweep only). */
#ifndef SETAE_SWEEP_IMPL_H
#define SETAE_SWEEP_IMPL_H

#include <pthread.h>
#include <stdatomic.h>

#include "setae/sweep.h"

/* The key sequence of a summary, shared by every row that prints the same keys. */
typedef struct {
  char *keys;   /* the keys, each NUL-terminated, one after another */
  size_t len;   /* bytes of keys */
  size_t nkeys;
  size_t first; /* the first point (in grid order) whose row has it */
} sweep_schema;

/* One finished point. */
typedef struct {
  char *status;   /* "ok" or the error's name */
  char *message;  /* "" for ok */
  size_t schema;  /* index into schemas (rows with no cells: SIZE_MAX) */
  char *values;   /* the cells' text, each NUL-terminated, in the schema's order */
  size_t nvalues;
} sweep_row;

struct setae_sweep {
  setae_scene *scene;
  size_t nkeys;
  char *keys[SETAE_SWEEP_KEYS_MAX];
  setae_sweep_spec specs[SETAE_SWEEP_KEYS_MAX];
  int lhs;
  size_t samples;
  unsigned long seed;
  int prepared;
  size_t npoints;
  double *design; /* LHS: npoints x nkeys values; NULL for a grid (computed from the index) */
  sweep_row **rows; /* npoints entries, NULL until the point is finished (or once spooled) */
  unsigned char *state; /* npoints entries: POINT_NONE, POINT_HELD (in rows) or POINT_SPOOLED */
  FILE *spool;          /* the rows written in grid order (setae_sweep_spool), or NULL */
  size_t next_spool;    /* the first point not yet spooled */
  int spool_errno;      /* a failed write to the spool (the sweep stops) */
  int out_of_memory;    /* a row could not be stored (the sweep stops) */
  sweep_schema *schemas;
  size_t nschemas, cap_schemas;
  size_t ndone, nfailed;
  unsigned threads;
  setae_sweep_progress_fn progress;
  void *progress_ctx;
  atomic_int stop;
  pthread_mutex_t lock;
};

enum { POINT_NONE = 0, POINT_HELD = 1, POINT_SPOOLED = 2 };

/* %.15g if it reads back as v, else %.17g (both exact), "nan" for NaN (outlen >= 32). */
void setae_sweep_format_number(char *out, size_t outlen, double v);

/* Frees a row (NULL accepted). */
void setae_sweep_row_free(sweep_row *r);

#endif
