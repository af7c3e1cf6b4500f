/* test_output_txn.c: the output transaction commits every file or none, refuses outputs that are
 * inputs or are named twice, and its writers refuse non-finite values before writing. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "setae/error.h"
#include "setae/io.h"
#include "io/output_hooks.h"

#include "scratch.h"

static int write_text(FILE *f, const void *ctx, char *err, size_t errlen) {
  (void)err, (void)errlen;
  return fputs(ctx, f) == EOF ? SETAE_ERR_IO : SETAE_OK;
}

/* writes half and then fails, as a writer that meets bad data late would */
static int write_fail(FILE *f, const void *ctx, char *err, size_t errlen) {
  fputs(ctx, f);
  snprintf(err, errlen, "row 7: broken on purpose");
  return SETAE_ERR_INVALID;
}

static const setae_row good_rows[] = {{0, 0.1, 1, 2, SETAE_PHASE_LOADING, 0},
                                      {1, 0.1, 1, 1, SETAE_PHASE_PINNED, 0},
                                      {2, NAN, 0, 0, SETAE_PHASE_DETACHED, 1}};

int main(void) {
  snprintf(dir, sizeof dir, "/tmp/setae_output_txn_XXXXXX");
  if (!mkdtemp(dir)) return 1;
  char err[512];
  setae_output *o = NULL;

  /* all files commit together */
  CHECK(setae_output_begin(&o) == SETAE_OK);
  CHECK(setae_output_add(o, at("one"), write_text, "1\n", err, sizeof err) == SETAE_OK);
  CHECK(setae_output_add(o, at("two"), write_text, "2\n", err, sizeof err) == SETAE_OK);
  CHECK(entries() == 2 && access(at("one"), F_OK) != 0); /* only the temporary files so far */
  CHECK(setae_output_temp_path(o, at("one")) != NULL);
  CHECK(setae_output_temp_path(o, at("three")) == NULL);
  CHECK(holds(setae_output_temp_path(o, at("two")), "2\n")); /* readable before the commit */
  CHECK(setae_output_commit(o, err, sizeof err) == SETAE_OK);
  CHECK(setae_output_commit(o, err, sizeof err) == SETAE_ERR_STATE);
  CHECK(setae_output_add(o, at("x"), write_text, "", err, sizeof err) == SETAE_ERR_STATE);
  setae_output_abort(&o);
  CHECK(o == NULL);
  setae_output_abort(&o);
  setae_output_abort(NULL);
  CHECK(holds(at("one"), "1\n") && holds(at("two"), "2\n") && entries() == 2);

  /* ... or none: a later failure leaves every existing target as it was and no temp file */
  CHECK(setae_output_begin(&o) == SETAE_OK);
  CHECK(setae_output_add(o, at("one"), write_text, "new 1\n", err, sizeof err) == SETAE_OK);
  CHECK(setae_output_add(o, at("nodir/x"), write_text, "", err, sizeof err) == SETAE_ERR_IO);
  CHECK(strstr(err, "nodir/x: cannot write") != NULL);
  setae_output_abort(&o);
  CHECK(holds(at("one"), "1\n") && entries() == 2);
  /* a writer that fails half way: its message, prefixed with the file, and nothing left */
  CHECK(setae_output_begin(&o) == SETAE_OK);
  CHECK(setae_output_add(o, at("one"), write_text, "new 1\n", err, sizeof err) == SETAE_OK);
  CHECK(setae_output_add(o, at("two"), write_fail, "half", err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(strstr(err, "two: row 7: broken on purpose") != NULL);
  setae_output_abort(&o);
  CHECK(holds(at("one"), "1\n") && holds(at("two"), "2\n") && entries() == 2);
  /* a target that appears between add and commit is not clobbered */
  CHECK(setae_output_begin(&o) == SETAE_OK);
  CHECK(setae_output_add(o, at("one"), write_text, "new 1\n", err, sizeof err) == SETAE_OK);
  CHECK(setae_output_add(o, at("late"), write_text, "ours", err, sizeof err) == SETAE_OK);
  put(at("late"), "theirs");
  CHECK(setae_output_commit(o, err, sizeof err) == SETAE_ERR_IO);
  CHECK(strstr(err, "late: changed") != NULL);
  setae_output_abort(&o);
  CHECK(holds(at("one"), "1\n") && holds(at("late"), "theirs") && entries() == 3);
  unlink(at("late"));

  /* a rename that fails half way through the commit: the renames before it are undone */
  for (size_t k = 0; k < 3; k++) {
    CHECK(setae_output_begin(&o) == SETAE_OK);
    CHECK(setae_output_add(o, at("one"), write_text, "new 1\n", err, sizeof err) == SETAE_OK);
    CHECK(setae_output_add(o, at("fresh"), write_text, "new\n", err, sizeof err) == SETAE_OK);
    CHECK(setae_output_add(o, at("two"), write_text, "new 2\n", err, sizeof err) == SETAE_OK);
    setae_output_fail_rename(o, k);
    CHECK(setae_output_commit(o, err, sizeof err) == SETAE_ERR_IO);
    CHECK(strstr(err, "cannot rename its temporary file into place") && strstr(err, "nothing written"));
    setae_output_abort(&o);
    CHECK(holds(at("one"), "1\n") && holds(at("two"), "2\n") && access(at("fresh"), F_OK) != 0);
    CHECK(entries() == 2); /* no temporary file, no backup left */
  }

  /* an output may not be an input: by inode, so also through another name or a hard link */
  put(at("scene.csv"), "[material]\n");
  CHECK(link(at("scene.csv"), at("hard.csv")) == 0);
  CHECK(setae_output_begin(&o) == SETAE_OK);
  CHECK(setae_output_protect(o, at("scene.csv"), err, sizeof err) == SETAE_OK);
  CHECK(setae_output_protect(o, at("missing.ini"), err, sizeof err) == SETAE_ERR_IO);
  CHECK(setae_output_add(o, at("scene.csv"), write_text, "", err, sizeof err) == SETAE_ERR_IO);
  CHECK(strstr(err, "is the input file") != NULL);
  CHECK(setae_output_add(o, at("./hard.csv"), write_text, "", err, sizeof err) == SETAE_ERR_IO);
  CHECK(strstr(err, "hard.csv: is the input file") != NULL);
  /* and one target may not be named twice */
  CHECK(setae_output_add(o, at("t.csv"), write_text, "a", err, sizeof err) == SETAE_OK);
  CHECK(setae_output_add(o, at("./t.csv"), write_text, "b", err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(strstr(err, "named twice") != NULL);
  CHECK(setae_output_add(o, at(""), write_text, "b", err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(setae_output_add(o, "", write_text, "b", err, sizeof err) == SETAE_ERR_INVALID);
  /* reserve (for another program) and discard */
  const char *tmp = NULL;
  CHECK(setae_output_reserve(o, at("fig.png"), &tmp, err, sizeof err) == SETAE_OK);
  CHECK(tmp && access(tmp, F_OK) == 0);
  char tmpcopy[512];
  snprintf(tmpcopy, sizeof tmpcopy, "%s", tmp ? tmp : "");
  CHECK(setae_output_discard(o, at("fig.png")) == SETAE_OK);
  CHECK(access(tmpcopy, F_OK) != 0);
  CHECK(setae_output_discard(o, at("fig.png")) == SETAE_ERR_INVALID);
  CHECK(setae_output_commit(o, err, sizeof err) == SETAE_OK);
  setae_output_abort(&o);
  CHECK(holds(at("t.csv"), "a") && holds(at("scene.csv"), "[material]\n"));
  CHECK(access(at("fig.png"), F_OK) != 0);
  CHECK(entries() == 5);

  /* escaped names in the messages: one line */
  CHECK(setae_output_begin(&o) == SETAE_OK);
  CHECK(setae_output_add(o, at("no\ndir/\x1b[2J"), write_text, "", err, sizeof err) != SETAE_OK);
  CHECK(strchr(err, '\n') == NULL && strchr(err, '\x1b') == NULL && strstr(err, "no\\ndir/\\x1b[2J"));
  setae_output_abort(&o);

  /* the writers: finite values only (NaN delta on a detached row is "does not apply") */
  CHECK(setae_output_begin(&o) == SETAE_OK);
  CHECK(setae_output_add_rows(o, at("rows.csv"), 3, good_rows, err, sizeof err) == SETAE_OK);
  setae_row bad[3];
  memcpy(bad, good_rows, sizeof bad);
  bad[1].Q = -INFINITY;
  CHECK(setae_output_add_rows(o, at("bad.csv"), 3, bad, err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(strstr(err, "bad.csv: row 2: Q = -inf is not finite") != NULL);
  memcpy(bad, good_rows, sizeof bad);
  bad[1].delta = NAN; /* pinned: delta applies */
  CHECK(setae_output_add_rows(o, at("bad.csv"), 3, bad, err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(strstr(err, "row 2: delta = nan") != NULL);
  memcpy(bad, good_rows, sizeof bad);
  bad[2].t = INFINITY;
  CHECK(setae_output_add_rows(o, at("bad.csv"), 3, bad, err, sizeof err) == SETAE_ERR_INVALID);
  const setae_pressure_row pr[] = {{1, 0, 2}, {1, 0.5, INFINITY}};
  CHECK(setae_output_add_pressure_rows(o, at("p.csv"), 1, pr, err, sizeof err) == SETAE_OK);
  CHECK(setae_output_add_pressure_rows(o, at("pbad.csv"), 2, pr, err, sizeof err) ==
        SETAE_ERR_INVALID);
  CHECK(strstr(err, "pressure row 2: p = inf") != NULL);
  CHECK(setae_output_add_csv(o, at("none.csv"), NULL, err, sizeof err) == SETAE_ERR_STATE);
  CHECK(setae_output_commit(o, err, sizeof err) == SETAE_OK);
  setae_output_abort(&o);
  CHECK(holds(at("rows.csv"), "t,delta,a,Q,phase\n0,0.1,1,2,loading\n1,0.1,1,1,pinned\n"
                              "2,nan,0,0,detached\n"));
  CHECK(holds(at("p.csv"), "t,r,p\n1,0,2\n"));
  CHECK(access(at("bad.csv"), F_OK) != 0 && access(at("pbad.csv"), F_OK) != 0);
  CHECK(entries() == 7);

  /* the summary: NaN means "does not apply", infinities are refused */
  setae_summary S;
  memset(&S, 0, sizeof S);
  S.t_inc = S.Q_inc = NAN;
  CHECK(setae_summary_check_finite(&S, err, sizeof err) == SETAE_OK);
  S.Q_pulloff = -INFINITY;
  CHECK(setae_summary_check_finite(&S, err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(strstr(err, "Q_pulloff = -inf is not finite") != NULL);
  CHECK(setae_summary_check_finite(NULL, err, sizeof err) == SETAE_ERR_STATE);

  DIR *d = opendir(dir);
  for (struct dirent *e; d && (e = readdir(d));)
    if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) unlink(at(e->d_name));
  if (d) closedir(d);
  rmdir(dir);
  CHECK_DONE();
}
