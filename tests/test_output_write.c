/* test_output_write.c: setae_write_csv / setae_write_pressure_csv never replace a special file
 * (FIFO, symbolic link, device, directory), never touch an existing PATH.tmp, and leave no
 * temporary file behind. Uses only the one-file writers, so it runs against any version. */
#define _XOPEN_SOURCE 700 /* mknod */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include "check.h"
#include "testkit.h"
#include "setae/error.h"
#include "setae/io.h"
#include "setae/solver.h"

#include "scratch.h"

static setae_solver *solved(void) {
  setae_scene *sc = winkler_slp_scene();
  setae_solver *sv = NULL;
  if (sc) setae_scene_set_output(sc, 11, NAN);
  if (sc) setae_solver_create(sc, &sv);
  if (sv) setae_solver_set_pressure_times(sv, 2, (const double[]){1, 11}, 5);
  if (sv && setae_solver_run(sv) != SETAE_OK) setae_solver_free(&sv);
  setae_scene_free(&sc);
  return sv;
}

/* path is refused with an error naming it and what it is, and is still of the given kind */
static int refused(const setae_solver *sv, const char *path, const char *kind) {
  char err[512] = "";
  struct stat a, b;
  int had = lstat(path, &a) == 0;
  int st = setae_write_csv(path, sv, err, sizeof err);
  int st2 = setae_write_pressure_csv(path, sv, err, sizeof err);
  int ok = st != SETAE_OK && st2 != SETAE_OK && strstr(err, path) && strstr(err, kind) &&
           had && lstat(path, &b) == 0 && a.st_ino == b.st_ino && a.st_mode == b.st_mode;
  if (!ok) fprintf(stderr, "%s: status %d, '%s'\n", path, st, err);
  return ok;
}

int main(void) {
  snprintf(dir, sizeof dir, "/tmp/setae_output_write_XXXXXX");
  if (!mkdtemp(dir)) return 1;
  setae_solver *sv = solved();
  CHECK(sv != NULL);
  if (!sv) CHECK_DONE();
  char err[512];

  /* a plain write works and leaves only the file */
  CHECK(setae_write_csv(at("a.csv"), sv, err, sizeof err) == SETAE_OK);
  CHECK(setae_write_pressure_csv(at("p.csv"), sv, err, sizeof err) == SETAE_OK);
  CHECK(entries() == 2);
  FILE *f = fopen(at("a.csv"), "r");
  char head[64] = "";
  CHECK(f && fgets(head, sizeof head, f) && !strcmp(head, "t,delta,a,Q,phase\n"));
  if (f) fclose(f);
  /* the file gets the mode fopen would give it (0666 & ~umask), not mkstemp's 0600 */
  mode_t old = umask(022);
  struct stat st;
  CHECK(setae_write_csv(at("m.csv"), sv, err, sizeof err) == SETAE_OK);
  CHECK(stat(at("m.csv"), &st) == 0 && (st.st_mode & 0777) == 0644);
  umask(old);
  unlink(at("m.csv"));

  /* an existing PATH.tmp is someone else's file: untouched, and no temp file is left */
  put(at("b.csv.tmp"), "precious");
  CHECK(setae_write_csv(at("b.csv"), sv, err, sizeof err) == SETAE_OK);
  CHECK(holds(at("b.csv.tmp"), "precious"));
  CHECK(entries() == 4);

  /* special files are refused and stay what they were */
  CHECK(mkfifo(at("fifo"), 0600) == 0);
  CHECK(refused(sv, at("fifo"), "FIFO"));
  put(at("pointee"), "kept");
  CHECK(symlink("pointee", at("link")) == 0);
  CHECK(refused(sv, at("link"), "symbolic link"));
  CHECK(holds(at("pointee"), "kept"));
  CHECK(symlink("nowhere", at("dangling")) == 0);
  CHECK(refused(sv, at("dangling"), "symbolic link"));
  CHECK(mkdir(at("sub"), 0700) == 0);
  CHECK(refused(sv, at("sub"), "directory"));
  /* as root the old writer replaced a device node (never try that on /dev/null): a node of
   * our own, where we may make one */
  if (mknod(at("null"), S_IFCHR | 0600, makedev(1, 3)) == 0)
    CHECK(refused(sv, at("null"), "character device"));
  int n = entries();
  /* a write into a missing directory fails, naming the file, and creates nothing */
  CHECK(setae_write_csv(at("nodir/x.csv"), sv, err, sizeof err) == SETAE_ERR_IO);
  CHECK(strstr(err, "nodir/x.csv") != NULL);
  CHECK(entries() == n);

  setae_solver_free(&sv);
  /* clean up without a shell */
  DIR *d = opendir(dir);
  for (struct dirent *e; d && (e = readdir(d));) {
    if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
    const char *p = at(e->d_name);
    if (rmdir(p) != 0) unlink(p);
  }
  if (d) closedir(d);
  rmdir(dir);
  CHECK_DONE();
}
