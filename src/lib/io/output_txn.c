/* output_txn.c: output transactions (every file of a run commits together, or none; see io.h). */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "setae/error.h"
#include "setae/io.h"
#include "io/output_hooks.h"
#include "io/output_signals.h"
#include "io/output_units.h"
#include "util/grow.h"

typedef struct {
  char *path;          /* the target, as given */
  const char *base;    /* its last component (inside path) */
  char *tmp;           /* its temporary file; NULL once renamed */
  dev_t dir_dev;       /* the directory it is in */
  ino_t dir_ino;
  int existed;         /* 1 if the target existed (a regular file) when it was added */
  dev_t dev;
  ino_t ino;
  char *backup;        /* during a commit: a hard link to the existing target, to restore it */
} target;

typedef struct {
  char *path;
  dev_t dev;
  ino_t ino;
} input;

struct setae_output {
  target *t;
  size_t n, cap;
  input *in;
  size_t nin, capin;
  int done; /* committed (or the commit failed): nothing more may be added */
  size_t fail_rename; /* test hook (output_hooks.h): the rename of target fail_rename - 1 fails */
  size_t fail_space;  /* test hook (output_hooks.h): target fail_space - 1 is written to /dev/full */
  size_t added;       /* targets added so far (for fail_space) */
  setae_output *next; /* the open transactions (the signal handler's list) */
  char *dir;          /* a directory created for the targets (setae_output_created_dir) */
  int committed;
  char unit[3][16]; /* issue 21: length, force, time of the CSV headers ("" : none) */
};

/* issue 21 (io/output_units.h, io.h) */
int setae_output_set_units(setae_output *o, const setae_scene *scene) {
  if (!o) return SETAE_ERR_INVALID;
  const char *u[3] = {NULL, NULL, NULL};
  setae_scene_units(scene, &u[0], &u[1], &u[2]);
  for (int i = 0; i < 3; i++) snprintf(o->unit[i], sizeof o->unit[i], "%s", u[i] ? u[i] : "");
  return SETAE_OK;
}

const char *setae_output_unit(const setae_output *o, int which) {
  return o && which >= 0 && which < 3 && o->unit[which][0] ? o->unit[which] : NULL;
}

/* ---- signals (see io.h): the open transactions, their handler, the children to kill ----
 * Every change of what the handler reads (the list, a transaction's targets and their
 * temporary names, the children) is made with the guarded signals blocked on the calling
 * thread, so the handler never sees it half made on that thread. */
static const int guarded[] = {SIGHUP, SIGINT, SIGQUIT, SIGTERM, SIGPIPE, SIGXFSZ};
#define NGUARDED (sizeof guarded / sizeof guarded[0])
#define NCHILDREN 16
static pthread_mutex_t g_lock = PTHREAD_MUTEX_INITIALIZER;
static setae_output *volatile g_open;
static size_t g_nopen;
static struct sigaction g_old[NGUARDED];
static int g_installed[NGUARDED];
static volatile sig_atomic_t g_child[NCHILDREN]; /* pids (0: free) */

static void block_guarded(sigset_t *old) {
  sigset_t s;
  sigemptyset(&s);
  for (size_t k = 0; k < NGUARDED; k++)
    sigaddset(&s, guarded[k]);
  pthread_sigmask(SIG_BLOCK, &s, old);
}

static void restore_mask(const sigset_t *old) { pthread_sigmask(SIG_SETMASK, old, NULL); }

void setae_output_block_signals(sigset_t *old) { block_guarded(old); }
void setae_output_restore_signals(const sigset_t *old) { restore_mask(old); }

/* Async-signal-safe: kills and reaps the children, removes every temporary file. */
static void cleanup_all(void) {
  for (size_t k = 0; k < NCHILDREN; k++) {
    pid_t c = (pid_t)g_child[k];
    if (c > 0) {
      kill(c, SIGKILL);
      while (waitpid(c, NULL, 0) < 0 && errno == EINTR) continue;
      g_child[k] = 0;
    }
  }
  for (setae_output *o = g_open; o; o = o->next)
    for (size_t k = 0; k < o->n; k++)
      if (o->t[k].tmp) unlink(o->t[k].tmp);
  for (setae_output *o = g_open; o; o = o->next)
    if (o->dir && !o->committed) rmdir(o->dir);
}

void setae_output_signal_exit(int sig) {
  int e = errno;
  cleanup_all();
  struct sigaction dfl;
  memset(&dfl, 0, sizeof dfl);
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  sigaction(sig, &dfl, NULL);
  sigset_t s;
  sigemptyset(&s);
  sigaddset(&s, sig);
  pthread_sigmask(SIG_UNBLOCK, &s, NULL);
  raise(sig);
  errno = e;
  _exit(128 + sig); /* a signal whose default action does not end the program */
}

static void on_signal(int sig, siginfo_t *info, void *uc) {
  for (size_t k = 0; k < NGUARDED; k++) {
    if (guarded[k] != sig) continue;
    const struct sigaction *old = &g_old[k];
    if (old->sa_flags & SA_SIGINFO) {
      if (old->sa_sigaction) {
        old->sa_sigaction(sig, info, uc);
        return;
      }
    } else if (old->sa_handler != SIG_DFL && old->sa_handler != SIG_IGN) {
      old->sa_handler(sig);
      return;
    }
  }
  setae_output_signal_exit(sig);
}

/* o joins the open transactions (the handler installed with the first). */
static void guard_enter(setae_output *o) {
  sigset_t m;
  pthread_mutex_lock(&g_lock);
  block_guarded(&m);
  if (g_nopen++ == 0)
    for (size_t k = 0; k < NGUARDED; k++) {
      struct sigaction cur, sa;
      g_installed[k] = 0;
      if (sigaction(guarded[k], NULL, &cur) != 0 ||
          (!(cur.sa_flags & SA_SIGINFO) && cur.sa_handler == SIG_IGN))
        continue;
      memset(&sa, 0, sizeof sa);
      sa.sa_sigaction = on_signal;
      sa.sa_flags = SA_SIGINFO | SA_RESTART;
      sigemptyset(&sa.sa_mask);
      for (size_t j = 0; j < NGUARDED; j++) /* one handler at a time */
        sigaddset(&sa.sa_mask, guarded[j]);
      g_old[k] = cur;
      if (sigaction(guarded[k], &sa, NULL) == 0) g_installed[k] = 1;
    }
  o->next = g_open;
  g_open = o;
  restore_mask(&m);
  pthread_mutex_unlock(&g_lock);
}

/* o leaves them (the previous actions back with the last, where the handler is still ours). */
static void guard_leave(setae_output *o) {
  sigset_t m;
  pthread_mutex_lock(&g_lock);
  block_guarded(&m);
  for (setae_output *volatile *p = &g_open; *p; p = &(*p)->next)
    if (*p == o) {
      *p = o->next;
      break;
    }
  if (--g_nopen == 0)
    for (size_t k = 0; k < NGUARDED; k++) {
      struct sigaction cur;
      if (g_installed[k] && sigaction(guarded[k], NULL, &cur) == 0 &&
          (cur.sa_flags & SA_SIGINFO) && cur.sa_sigaction == on_signal)
        sigaction(guarded[k], &g_old[k], NULL);
      g_installed[k] = 0;
    }
  restore_mask(&m);
  pthread_mutex_unlock(&g_lock);
}

int setae_output_spawnp(const char *file, char *const argv[], int in_fd, long *pid) {
  if (!file || !argv || !pid) return EINVAL;
  posix_spawn_file_actions_t fa;
  posix_spawnattr_t at;
  int rc = posix_spawn_file_actions_init(&fa);
  if (rc) return rc;
  rc = posix_spawnattr_init(&at);
  if (rc) {
    posix_spawn_file_actions_destroy(&fa);
    return rc;
  }
  if (in_fd < 0)
    rc = posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  else if (in_fd != 0) {
    rc = posix_spawn_file_actions_adddup2(&fa, in_fd, 0);
    if (!rc) rc = posix_spawn_file_actions_addclose(&fa, in_fd);
  }
  if (!rc) rc = posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  if (!rc) rc = posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  /* the child is registered before any guarded signal can act: they are blocked here, and the
   * child gets the caller's mask back */
  sigset_t m;
  block_guarded(&m);
  if (!rc) rc = posix_spawnattr_setsigmask(&at, &m);
  if (!rc) rc = posix_spawnattr_setflags(&at, POSIX_SPAWN_SETSIGMASK);
  extern char **environ;
  pid_t p = -1;
  if (!rc) rc = posix_spawnp(&p, file, &fa, &at, argv, environ);
  if (!rc) {
    *pid = (long)p;
    for (size_t k = 0; k < NCHILDREN; k++)
      if (g_child[k] == 0) {
        g_child[k] = (sig_atomic_t)p;
        break;
      }
  }
  restore_mask(&m);
  posix_spawnattr_destroy(&at);
  posix_spawn_file_actions_destroy(&fa);
  return rc;
}

int setae_output_waitpid(long pid, int *status) {
  /* wait without reaping, so the pid is not free for reuse while it is still registered */
  siginfo_t si;
  int r;
  while ((r = waitid(P_PID, (id_t)pid, &si, WEXITED | WNOWAIT)) < 0 && errno == EINTR) continue;
  sigset_t m;
  block_guarded(&m);
  for (size_t k = 0; k < NCHILDREN; k++)
    if (g_child[k] == (sig_atomic_t)pid) g_child[k] = 0;
  int st = 0;
  pid_t w;
  while ((w = waitpid((pid_t)pid, &st, 0)) < 0 && errno == EINTR) continue;
  int e = errno;
  restore_mask(&m);
  if (w < 0) {
    errno = e;
    return -1;
  }
  (void)r;
  if (status) *status = st;
  return 0;
}

/* err = "ESCAPED_PATH: " followed by the formatted text (err may be NULL). */
static void failf(char *err, size_t errlen, const char *path, const char *fmt, ...) {
  if (!err || errlen == 0) return;
  setae_escape(err, errlen, path);
  size_t n = strlen(err);
  if (n + 2 >= errlen) return;
  memcpy(err + n, ": ", 3);
  n += 2;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err + n, errlen - n, fmt, ap);
  va_end(ap);
}

static const char *kind_of(mode_t m) {
  if (S_ISLNK(m)) return "a symbolic link";
  if (S_ISFIFO(m)) return "a FIFO";
  if (S_ISDIR(m)) return "a directory";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISSOCK(m)) return "a socket";
  return "a special file";
}

int setae_output_begin(setae_output **out) {
  if (!out) return SETAE_ERR_INVALID;
  *out = calloc(1, sizeof **out);
  if (!*out) return SETAE_ERR_NOMEM;
  guard_enter(*out);
  return SETAE_OK;
}

int setae_output_protect(setae_output *o, const char *path, char *err, size_t errlen) {
  if (!o || !path) return SETAE_ERR_INVALID;
  struct stat st;
  if (stat(path, &st) != 0) {
    failf(err, errlen, path, "cannot stat: %s", strerror(errno));
    return SETAE_ERR_IO;
  }
  input *ni = setae_grow(o->in, &o->capin, o->nin, sizeof *ni);
  if (!ni) return SETAE_ERR_NOMEM;
  o->in = ni;
  char *p = strdup(path);
  if (!p) return SETAE_ERR_NOMEM;
  o->in[o->nin++] = (input){p, st.st_dev, st.st_ino};
  return SETAE_OK;
}

/* Checks the target path (see io.h) and fills *t (path copied) without creating anything. */
static int check_target(const setae_output *o, const char *path, target *t, char *err,
                        size_t errlen) {
  memset(t, 0, sizeof *t);
  if (!path || !*path) {
    if (err) snprintf(err, errlen, "an output file name is empty");
    return SETAE_ERR_INVALID;
  }
  const char *slash = strrchr(path, '/');
  const char *base = slash ? slash + 1 : path;
  if (!*base || !strcmp(base, ".") || !strcmp(base, "..")) {
    failf(err, errlen, path, "is not a file name");
    return SETAE_ERR_INVALID;
  }
  struct stat st;
  if (lstat(path, &st) == 0) {
    if (!S_ISREG(st.st_mode)) {
      failf(err, errlen, path, "is %s, not a regular file; refusing to replace it",
            kind_of(st.st_mode));
      return SETAE_ERR_IO;
    }
    for (size_t k = 0; k < o->nin; k++)
      if (o->in[k].dev == st.st_dev && o->in[k].ino == st.st_ino) {
        char in[512];
        failf(err, errlen, path, "is the input file %s; refusing to overwrite it",
              setae_escape(in, sizeof in, o->in[k].path));
        return SETAE_ERR_IO;
      }
    t->existed = 1;
    t->dev = st.st_dev;
    t->ino = st.st_ino;
  } else if (errno != ENOENT) {
    failf(err, errlen, path, "cannot write: %s", strerror(errno));
    return SETAE_ERR_IO;
  }
  /* the directory: "." when path has no slash, "/" for "/name" */
  size_t dl = slash ? (size_t)(slash - path) : 0;
  char *dir = malloc(dl + 2);
  if (!dir) return SETAE_ERR_NOMEM;
  if (!slash)
    memcpy(dir, ".", 2);
  else if (dl == 0)
    memcpy(dir, "/", 2);
  else {
    memcpy(dir, path, dl);
    dir[dl] = '\0';
  }
  int rc = stat(dir, &st);
  int e = errno;
  free(dir);
  if (rc != 0 || !S_ISDIR(st.st_mode)) {
    failf(err, errlen, path, "cannot write: %s", strerror(rc ? e : ENOTDIR));
    return SETAE_ERR_IO;
  }
  t->dir_dev = st.st_dev;
  t->dir_ino = st.st_ino;
  for (size_t k = 0; k < o->n; k++) {
    const target *u = &o->t[k];
    if ((u->dir_dev == t->dir_dev && u->dir_ino == t->dir_ino && !strcmp(u->base, base)) ||
        (t->existed && u->existed && u->dev == t->dev && u->ino == t->ino)) {
      char other[512];
      failf(err, errlen, path, "is named twice as an output (also as %s)",
            setae_escape(other, sizeof other, u->path));
      return SETAE_ERR_INVALID;
    }
  }
  t->path = strdup(path);
  if (!t->path) return SETAE_ERR_NOMEM;
  t->base = t->path + (base - path);
  return SETAE_OK;
}

/* A new file beside t's target, named after it with suffix (ending in XXXXXX), made by mkstemp;
 * its descriptor, with the name in *name (the caller's), or -1. */
static int unique_beside(const target *t, const char *suffix, char **name) {
  size_t dl = (size_t)(t->base - t->path); /* the directory part, with its slash */
  size_t bl = strlen(t->base), sl = strlen(suffix);
  if (bl > 200) bl = 200; /* leave room for the suffix within NAME_MAX */
  char *tmp = malloc(dl + bl + sl + 1);
  *name = NULL;
  if (!tmp) {
    errno = ENOMEM;
    return -1;
  }
  memcpy(tmp, t->path, dl + bl);
  memcpy(tmp + dl + bl, suffix, sl + 1);
  int fd = mkstemp(tmp);
  if (fd < 0) {
    int e = errno;
    free(tmp);
    errno = e;
    return -1;
  }
  *name = tmp;
  return fd;
}

/* Creates the temporary file of t beside it, with mode 0666 & ~umask; returns its descriptor
 * (t->tmp set) or -1 with err filled. */
static int make_temp(target *t, char *err, size_t errlen) {
  char *tmp;
  int fd = unique_beside(t, ".tmp-XXXXXX", &tmp);
  if (fd < 0) {
    failf(err, errlen, t->path, "cannot create a temporary file beside it: %s", strerror(errno));
    return -1;
  }
  mode_t mask = umask(0);
  umask(mask);
  if (fchmod(fd, (mode_t)(0666 & ~mask)) != 0) {
    failf(err, errlen, t->path, "cannot set the mode of its temporary file: %s", strerror(errno));
    close(fd);
    unlink(tmp);
    free(tmp);
    return -1;
  }
  t->tmp = tmp;
  return fd;
}

static void target_drop(target *t) {
  if (t->tmp) unlink(t->tmp);
  if (t->backup) unlink(t->backup);
  free(t->tmp);
  free(t->backup);
  free(t->path);
  memset(t, 0, sizeof *t);
}

/* Drops the last target of o (its temporary file removed), with the signals blocked. */
static void drop_last(setae_output *o) {
  sigset_t m;
  block_guarded(&m);
  target_drop(&o->t[--o->n]);
  restore_mask(&m);
}

/* A new target of an open transaction: path checked (check_target), the target appended to
 * o->t and its temporary file created beside it, open as *fd (with the signals blocked, so the
 * handler knows every temporary file there is). On failure nothing is left. */
static int new_target(setae_output *o, const char *path, int *fd, char *err, size_t errlen) {
  if (o->done) return SETAE_ERR_STATE;
  target t;
  int st = check_target(o, path, &t, err, errlen);
  if (st) return st;
  sigset_t m;
  block_guarded(&m);
  target *nt = setae_grow(o->t, &o->cap, o->n, sizeof *nt);
  if (!nt) {
    restore_mask(&m);
    target_drop(&t);
    return SETAE_ERR_NOMEM;
  }
  o->t = nt;
  o->t[o->n++] = t;
  *fd = make_temp(&o->t[o->n - 1], err, errlen);
  if (*fd < 0) {
    target_drop(&o->t[--o->n]);
    restore_mask(&m);
    return SETAE_ERR_IO;
  }
  restore_mask(&m);
  if (o->fail_space && o->fail_space == ++o->added) { /* test hook: a full disk */
    int full = open("/dev/full", O_WRONLY);
    if (full >= 0) {
      dup2(full, *fd);
      close(full);
    }
  }
  return SETAE_OK;
}
/* The errno of a failed write to f, whose stream error may have lost it: a writer stops at its
 * first failed fputs, and the stream keeps no errno (fflush then has nothing to write, and errno
 * may have been overwritten since). A failed fflush has just set errno; else one byte is written
 * past the end of the file again (and cut off), which reports what the disk says now (ENOSPC,
 * EDQUOT, EFBIG, EIO); else seen, the errno right after the writer, if it is a write's; else EIO. */
static int write_errno(FILE *f, int flushed, int seen) {
  if (flushed) return flushed;
  int fd = fileno(f);
  struct stat st;
  if (fd >= 0 && fstat(fd, &st) == 0) {
    ssize_t w = pwrite(fd, "\n", 1, st.st_size);
    if (w < 0 && errno != EINTR) return errno;
    if (w == 1 && ftruncate(fd, st.st_size) != 0) return errno;
  }
  switch (seen) {
  case ENOSPC: case EDQUOT: case EFBIG: case EIO: case EROFS: case EPIPE: case ENXIO:
    return seen;
  default: return EIO;
  }
}

int setae_output_add(setae_output *o, const char *path, setae_output_writer write,
                     const void *ctx, char *err, size_t errlen) {
  if (!o || !write) return SETAE_ERR_INVALID;
  int fd, st = new_target(o, path, &fd, err, errlen);
  if (st) return st;
  FILE *f = fdopen(fd, "w");
  if (!f) {
    failf(err, errlen, path, "cannot write: %s", strerror(errno));
    close(fd);
    drop_last(o);
    return SETAE_ERR_IO;
  }
  char inner[512] = "";
  errno = 0;
  st = write(f, ctx, inner, sizeof inner);
  int seen = errno, e = 0;
  errno = 0;
  if (fflush(f) != 0)
    e = write_errno(f, errno ? errno : EIO, seen);
  else if (ferror(f))
    e = write_errno(f, 0, seen);
  if (fclose(f) != 0 && !e) e = errno ? errno : EIO;
  if (st == SETAE_OK && e) st = SETAE_ERR_IO;
  if (st != SETAE_OK) {
    if (e)
      failf(err, errlen, path, "cannot write: %s", strerror(e));
    else
      failf(err, errlen, path, "%s", inner[0] ? inner : setae_strerror(st));
    drop_last(o);
    return st;
  }
  return SETAE_OK;
}

int setae_output_reserve(setae_output *o, const char *path, const char **tmp, char *err,
                         size_t errlen) {
  if (!o || !tmp) return SETAE_ERR_INVALID;
  int fd, st = new_target(o, path, &fd, err, errlen);
  if (st) return st;
  if (close(fd) != 0) {
    failf(err, errlen, path, "cannot write: %s", strerror(errno));
    drop_last(o);
    return SETAE_ERR_IO;
  }
  *tmp = o->t[o->n - 1].tmp;
  return SETAE_OK;
}

static target *find(const setae_output *o, const char *path) {
  if (!o || !path) return NULL;
  for (size_t k = 0; k < o->n; k++)
    if (!strcmp(o->t[k].path, path)) return &o->t[k];
  return NULL;
}

const char *setae_output_temp_path(const setae_output *o, const char *path) {
  const target *t = find(o, path);
  return t ? t->tmp : NULL;
}

int setae_output_discard(setae_output *o, const char *path) {
  target *t = find(o, path);
  if (!t || o->done) return t ? SETAE_ERR_STATE : SETAE_ERR_INVALID;
  sigset_t m;
  block_guarded(&m);
  target_drop(t);
  size_t k = (size_t)(t - o->t);
  memmove(t, t + 1, (o->n - k - 1) * sizeof *t);
  o->n--;
  restore_mask(&m);
  return SETAE_OK;
}

static void unlink_temps(setae_output *o) {
  for (size_t k = 0; k < o->n; k++)
    if (o->t[k].tmp) {
      unlink(o->t[k].tmp);
      free(o->t[k].tmp);
      o->t[k].tmp = NULL;
    }
}

/* A hard link to t's existing target under a fresh name beside it (t->backup), so that a failed
 * commit can put the original back with one rename. 0, or -1 where the file system has no hard
 * links (the commit goes on without a way back for this target). */
static int make_backup(target *t) {
  for (int tries = 0; tries < 8; tries++) {
    char *name;
    int fd = unique_beside(t, ".old-XXXXXX", &name);
    if (fd < 0) return -1;
    close(fd);
    unlink(name); /* the name is ours to take; link() wants it free */
    if (link(t->path, name) == 0) {
      t->backup = name;
      return 0;
    }
    int e = errno;
    free(name);
    if (e != EEXIST) return -1;
  }
  return -1;
}

/* Undoes the renames of targets 0..k-1 of a failed commit: each existing target gets its
 * original file back, each new one is removed. Returns the number that could not be undone. */
static size_t roll_back(setae_output *o, size_t k) {
  size_t lost = 0;
  for (size_t j = 0; j < k; j++) {
    target *t = &o->t[j];
    if (t->existed ? !t->backup || rename(t->backup, t->path) != 0 : unlink(t->path) != 0)
      lost++; /* a backup that could not be renamed back stays on disk: it is the original */
    free(t->backup);
    t->backup = NULL;
  }
  for (size_t j = k; j < o->n; j++) /* not renamed: the originals are still in place */
    if (o->t[j].backup) {
      unlink(o->t[j].backup);
      free(o->t[j].backup);
      o->t[j].backup = NULL;
    }
  return lost;
}

static int commit_blocked(setae_output *o, char *err, size_t errlen) {
  /* every target once more, just before the renames: still absent, or the same regular file */
  for (size_t k = 0; k < o->n; k++) {
    const target *t = &o->t[k];
    struct stat st;
    int rc = lstat(t->path, &st);
    int same = t->existed ? rc == 0 && S_ISREG(st.st_mode) && st.st_dev == t->dev &&
                                st.st_ino == t->ino
                          : rc != 0 && errno == ENOENT;
    if (!same) {
      failf(err, errlen, t->path, "changed while the outputs were written; nothing written");
      unlink_temps(o);
      return SETAE_ERR_IO;
    }
  }
  /* a way back for every existing target (needed only when there is more than one file) */
  for (size_t k = 0; k < o->n && o->n > 1; k++)
    if (o->t[k].existed) make_backup(&o->t[k]);
  for (size_t k = 0; k < o->n; k++) {
    target *t = &o->t[k];
    int rc = o->fail_rename == k + 1 ? (errno = EIO, -1) : rename(t->tmp, t->path);
    if (rc != 0) {
      int e = errno;
      size_t lost = roll_back(o, k);
      if (!lost)
        failf(err, errlen, t->path, "cannot rename its temporary file into place: %s; nothing "
                                    "written", strerror(e));
      else
        failf(err, errlen, t->path, "cannot rename its temporary file into place: %s; %zu "
                                    "output(s) before it could not be put back (an original is "
                                    "kept beside it as NAME.old-XXXXXX)", strerror(e), lost);
      unlink_temps(o);
      return SETAE_ERR_IO;
    }
    free(t->tmp);
    t->tmp = NULL;
  }
  for (size_t k = 0; k < o->n; k++)
    if (o->t[k].backup) {
      unlink(o->t[k].backup);
      free(o->t[k].backup);
      o->t[k].backup = NULL;
    }
  return SETAE_OK;
}

/* The commit with the guarded signals blocked: one that arrives acts after it (io.h). */
int setae_output_commit(setae_output *o, char *err, size_t errlen) {
  if (!o) return SETAE_ERR_INVALID;
  if (o->done) return SETAE_ERR_STATE;
  o->done = 1;
  sigset_t m;
  block_guarded(&m);
  int st = commit_blocked(o, err, errlen);
  if (!st) o->committed = 1;
  restore_mask(&m);
  return st;
}

int setae_output_created_dir(setae_output *o, const char *dir) {
  if (!o || !dir || o->dir) return SETAE_ERR_INVALID;
  char *d = strdup(dir);
  if (!d) return SETAE_ERR_NOMEM;
  sigset_t m;
  block_guarded(&m);
  o->dir = d;
  restore_mask(&m);
  return SETAE_OK;
}

void setae_output_fail_rename(setae_output *o, size_t k) {
  if (o) o->fail_rename = k + 1;
}

void setae_output_fail_space(setae_output *o, size_t k) {
  if (o) o->fail_space = k + 1;
}

void setae_output_abort(setae_output **o) {
  if (!o || !*o) return;
  setae_output *p = *o;
  sigset_t m;
  block_guarded(&m);
  for (size_t k = 0; k < p->n; k++) target_drop(&p->t[k]);
  p->n = 0;
  if (p->dir && !p->committed) rmdir(p->dir);
  restore_mask(&m);
  guard_leave(p);
  free(p->dir);
  for (size_t k = 0; k < p->nin; k++) free(p->in[k].path);
  free(p->t);
  free(p->in);
  free(p);
  *o = NULL;
}
