/* test_output_signals.c: while an output transaction is open, a signal whose action is the
 * default removes every temporary file (a target half written, one reserved) and kills the
 * children of setae_output_spawnp before the program ends by that signal; a handler of the
 * program's, installed before, gets the signal instead; after the last transaction ends, the
 * previous actions are back. Each case runs in a child process. */
#define _POSIX_C_SOURCE 200809L
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "check.h"
#include "setae/error.h"
#include "setae/io.h"

#include "scratch.h"

/* writes a line, then signals the program itself in the middle of the writer */
static int write_and_signal(FILE *f, const void *ctx, char *err, size_t errlen) {
  (void)err, (void)errlen;
  fputs("half a file\n", f);
  fflush(f);
  raise(*(const int *)ctx);
  return SETAE_OK;
}

static volatile sig_atomic_t g_got;
static void on_usr(int sig) { g_got = sig; }

/* the child: a reserved target, a sleeping child process, then a target whose writer raises */
static void child_case(int sig, int own_handler) {
  if (own_handler) {
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_usr;
    sigemptyset(&sa.sa_mask);
    sigaction(sig, &sa, NULL);
  } else {
    signal(sig, SIG_DFL);
  }
  setae_output *o = NULL;
  const char *tmp;
  char err[256];
  if (setae_output_begin(&o) || setae_output_reserve(o, at("fig.png"), &tmp, err, sizeof err))
    _exit(90);
  char a0[] = "sleep", a1[] = "30";
  char *argv[] = {a0, a1, NULL};
  long pid;
  if (setae_output_spawnp("sleep", argv, -1, &pid)) _exit(91);
  FILE *pf = fopen(at("child.pid"), "w");
  if (!pf) _exit(92);
  fprintf(pf, "%ld\n", pid);
  fclose(pf);
  int st = setae_output_add(o, at("data.csv"), write_and_signal, &sig, err, sizeof err);
  /* only with a handler of our own do we get here */
  if (!own_handler || g_got != sig || st) _exit(93);
  kill((pid_t)pid, SIGKILL);
  setae_output_waitpid(pid, NULL);
  setae_output_abort(&o);
  struct sigaction cur;
  sigaction(sig, NULL, &cur);
  _exit(cur.sa_handler == on_usr ? 0 : 94); /* our handler is back */
}

static void run_case(int sig, int own_handler) {
  pid_t p = fork();
  if (p == 0) child_case(sig, own_handler);
  int status = 0;
  waitpid(p, &status, 0);
  if (own_handler) {
    CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  } else {
    CHECK(WIFSIGNALED(status) && WTERMSIG(status) == sig);
    /* the sleeping child was killed and reaped */
    long cpid = 0;
    FILE *pf = fopen(at("child.pid"), "r");
    CHECK(pf && fscanf(pf, "%ld", &cpid) == 1);
    if (pf) fclose(pf);
    CHECK(cpid > 0 && kill((pid_t)cpid, 0) != 0);
  }
  unlink(at("child.pid"));
  CHECK(entries() == 0); /* no target, no temporary file */
}

int main(void) {
  snprintf(dir, sizeof dir, "/tmp/setae_output_sig_XXXXXX");
  if (!mkdtemp(dir)) return 1;
  run_case(SIGTERM, 0);
  run_case(SIGINT, 0);
  run_case(SIGHUP, 0);
  run_case(SIGINT, 1);
  run_case(SIGTERM, 1);
  (void)put, (void)holds;
  rmdir(dir);
  CHECK_DONE();
}
