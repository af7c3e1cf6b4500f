/* figures.c: gnuplot, run without a shell, and the figures drawn through it. */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli.h"
#include "setae/discrete.h"
#include "setae/error.h"
#include "setae/io.h"
#include "setae/scene.h"
#include "setae/solver.h"
#include "setae/version.h"

extern char **environ;

/* Runs gnuplot (looked up on PATH, no shell) with the script on its standard input, its
 * output to /dev/null. Returns 0 if it exited with status 0, else 1 with the reason in why. */
int cli_run_gnuplot(const char *script, size_t len, char *why, size_t whylen) {
  int fd[2];
  if (pipe(fd) != 0) {
    snprintf(why, whylen, "cannot create a pipe: %s", strerror(errno));
    return 1;
  }
  if (fcntl(fd[1], F_SETFD, FD_CLOEXEC) != 0) {
    snprintf(why, whylen, "cannot set up the pipe: %s", strerror(errno));
    close(fd[0]);
    close(fd[1]);
    return 1;
  }
  /* started through the output transactions, so a signal that ends setae ends gnuplot first
   * (before the temporary figure it draws is removed) */
  char arg0[] = "gnuplot";
  char *args[] = {arg0, NULL};
  long pid = -1;
  int rc = setae_output_spawnp("gnuplot", args, fd[0], &pid);
  close(fd[0]);
  if (rc) {
    snprintf(why, whylen, rc == ENOENT ? "gnuplot not found on PATH" : "cannot start gnuplot: %s",
             strerror(rc));
    close(fd[1]);
    return 1;
  }
  /* a gnuplot that exits early must not kill us with SIGPIPE */
  struct sigaction ign, old;
  memset(&ign, 0, sizeof ign);
  ign.sa_handler = SIG_IGN;
  sigemptyset(&ign.sa_mask);
  int restore = sigaction(SIGPIPE, &ign, &old) == 0;
  size_t done = 0;
  while (done < len) {
    ssize_t w = write(fd[1], script + done, len - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) break;
    done += (size_t)w;
  }
  close(fd[1]);
  if (restore) sigaction(SIGPIPE, &old, NULL);
  int status = 0;
  if (setae_output_waitpid(pid, &status) != 0) {
    snprintf(why, whylen, "cannot wait for gnuplot: %s", strerror(errno));
    return 1;
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && done == len) return 0;
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127)
    snprintf(why, whylen, "gnuplot not found on PATH");
  else if (WIFEXITED(status))
    snprintf(why, whylen, "gnuplot failed (exit status %d)", WEXITSTATUS(status));
  else
    snprintf(why, whylen, "gnuplot was killed by signal %d", WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  return 1;
}

int cli_draw(cli_script_fn script, const void *ctx, const char *png, char *why, size_t whylen) {
  char *text = NULL;
  size_t len = 0;
  FILE *m = open_memstream(&text, &len);
  int ok = m && script(m, ctx) == 0;
  if (m && fclose(m) != 0) ok = 0;
  int bad = 0;
  struct stat sb;
  if (!ok) {
    snprintf(why, whylen, "out of memory");
    bad = 1;
  } else if (cli_run_gnuplot(text, len, why, whylen) != 0) {
    bad = 1;
  } else if (!(stat(png, &sb) == 0 && sb.st_size > 0)) {
    snprintf(why, whylen, "gnuplot wrote no figure");
    bad = 1;
  }
  free(text);
  return bad;
}

