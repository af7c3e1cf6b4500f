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

static int format_of(const char *path);

/* The format the script's "set terminal WORD" (cli_figure_open's first line) names, or -1. */
static int script_format(const char *text);

/* 1 if the file starts with one of the format's magic byte strings */
static int has_magic(const char *path, int k);

/* SETAE_FIGURE_SCRIPT=FILE: a copy of the last gnuplot script drawn (for tests and for the
 * curious); a failure to write it is ignored */
static void keep_script(const char *text, size_t len) {
  const char *p = getenv("SETAE_FIGURE_SCRIPT");
  if (!p || !*p) return;
  FILE *f = fopen(p, "w");
  if (!f) return;
  fwrite(text, 1, len, f);
  fclose(f);
}

int cli_draw(cli_script_fn script, const void *ctx, const char *png, char *why, size_t whylen) {
  char *text = NULL;
  size_t len = 0;
  FILE *m = open_memstream(&text, &len);
  int ok = m && script(m, ctx) == 0;
  if (m && fclose(m) != 0) ok = 0;
  int bad = 0;
  struct stat sb;
  int k = ok ? script_format(text) : -1;
  if (ok) keep_script(text, len);
  if (!ok) {
    snprintf(why, whylen, "out of memory");
    bad = 1;
  } else if (cli_run_gnuplot(text, len, why, whylen) != 0) {
    bad = 1;
  } else if (!(stat(png, &sb) == 0 && sb.st_size > 0)) {
    snprintf(why, whylen, "gnuplot wrote no figure");
    bad = 1;
  } else if (k >= 0 && !has_magic(png, k)) {
    snprintf(why, whylen, "gnuplot wrote a file that is not %s", k == 0 ? "a PNG" : k == 1 ? "a PDF" : "an SVG");
    bad = 1;
  }
  free(text);
  return bad;
}

/* ---- issue 21: the figure's format, labels and palette ------------------------------------- */

/* The one rule from a figure's extension to its gnuplot terminal, and the format's first bytes
 * (what cli_draw checks): .png pngcairo, .pdf pdfcairo, .svg svg (gnuplot's own SVG terminal:
 * gnuplot 5 has no cairo-based one). */
static const struct {
  const char *ext, *term, *magic[2];
  size_t mlen[2];
} formats[] = {
    {".png", "pngcairo", {"\x89PNG\r\n\x1a\n", NULL}, {8, 0}},
    {".pdf", "pdfcairo", {"%PDF-", NULL}, {5, 0}},
    {".svg", "svg", {"<svg", "<?xml"}, {4, 5}},
};
#define NFORMATS (sizeof formats / sizeof formats[0])

static int format_of(const char *path) {
  size_t n = path ? strlen(path) : 0;
  for (size_t k = 0; k < NFORMATS; k++)
    if (n > 4 && strcasecmp(path + n - 4, formats[k].ext) == 0) return (int)k;
  return -1;
}

static int script_format(const char *text) {
  const char *t = strstr(text, "set terminal ");
  if (!t) return -1;
  t += strlen("set terminal ");
  for (size_t k = 0; k < NFORMATS; k++) {
    size_t n = strlen(formats[k].term);
    if (strncmp(t, formats[k].term, n) == 0 && t[n] == ' ') return (int)k;
  }
  return -1;
}

static int has_magic(const char *path, int k) {
  unsigned char head[16] = {0};
  FILE *f = fopen(path, "rb");
  if (!f) return 0;
  size_t got = fread(head, 1, sizeof head, f);
  fclose(f);
  for (int j = 0; j < 2; j++)
    if (formats[k].magic[j] && got >= formats[k].mlen[j] &&
        memcmp(head, formats[k].magic[j], formats[k].mlen[j]) == 0)
      return 1;
  return 0;
}

const char *cli_figure_terminal(const char *path) {
  int k = format_of(path);
  return k < 0 ? NULL : formats[k].term;
}

int cli_figure_check(const char *cmd, const char *opt, const char *path) {
  if (!path || format_of(path) >= 0) return 0;
  if (cmd) {
    char b[1024];
    fprintf(stderr, "%s: %s %s: expected a figure file ending in .png, .pdf or .svg\n", cmd, opt,
            ESC(b, path));
  }
  return EXIT_INPUT;
}

int cli_figure_open(FILE *f, const char *final, const char *tmp, int w, int h) {
  int k = format_of(final);
  if (k < 0) k = 0; /* refused before any run (cli_figure_check); named by setae: .png */
  int bad;
  if (k == 1) /* pdfcairo measures in inches: 96 pixels an inch */
    bad = fprintf(f, "set terminal pdfcairo size %.4gin,%.4gin noenhanced\n", w / 96.0,
                  h / 96.0) < 0;
  else if (k == 2)
    bad = fprintf(f, "set terminal svg size %d,%d noenhanced background rgb 'white'\n", w, h) < 0;
  else
    bad = fprintf(f, "set terminal pngcairo size %d,%d noenhanced\n", w, h) < 0;
  bad |= fputs("set output ", f) == EOF;
  bad |= setae_gnuplot_path(f, tmp) == EOF;
  bad |= fputc('\n', f) == EOF;
  return bad;
}

int cli_figure_palette(FILE *f) {
  /* viridis (matplotlib's, by van der Walt and Smith), sampled at 9 points */
  return fputs("set palette defined (0 '#440154', 1 '#472d7b', 2 '#3b528b', 3 '#2c728e', "
               "4 '#21918c', 5 '#28ae80', 6 '#5ec962', 7 '#addc30', 8 '#fde725')\n",
               f) == EOF;
}

/* length^a force^b time^c as "N/mm^2"; "" when dimensionless */
static void compose_unit(char *buf, size_t n, const char *const u[3], const int e[3]) {
  size_t used = 0;
  buf[0] = '\0';
  for (int pass = 0; pass < 2; pass++) {
    int first = 1;
    for (int k = 0; k < 3; k++) {
      int p = pass ? -e[k] : e[k];
      if (p <= 0) continue;
      if (pass && first) used += (size_t)snprintf(buf + used, used < n ? n - used : 0, "%s", used ? "/" : "1/");
      else if (!first) used += (size_t)snprintf(buf + used, used < n ? n - used : 0, pass ? "/" : ".");
      used += (size_t)snprintf(buf + used, used < n ? n - used : 0, p > 1 ? "%s^%d" : "%s", u[k], p);
      first = 0;
    }
  }
}

int cli_key_label(char *buf, size_t n, const char *key, const char *const u[3]) {
  /* the dimension of each numeric scene key: exponents of length, force, time */
  static const struct {
    const char *key;
    int e[3];
  } dims[] = {
      {"adhesion.p_c", {-2, 1, 0}},      {"adhesion.dl_max", {1, 0, 0}},
      {"foundation.k_inf", {-3, 1, 0}},  {"material.rho", {0, 0, 0}},
      {"material.tau", {0, 0, 1}},       {"protocol.t_hold", {0, 0, 1}},
      {"protocol.V", {1, 0, -1}},        {"protocol.delta_max", {1, 0, 0}},
      {"protocol.Q_max", {0, 1, 0}},     {"adhesion.P_c", {0, 1, 0}},
      {"foundation.E_inf", {-2, 1, 0}},  {"foundation.b", {1, 0, 0}},
      {"foundation.l", {1, 0, 0}},       {"foundation.spacing", {1, 0, 0}},
      {"adhesion.m", {0, 0, 0}},         {"adhesion.cv", {0, 0, 0}},
      {"adhesion.seed", {0, 0, 0}},      {"punch.R", {1, 0, 0}},
      {"adhesion.Gc", {-1, 1, 0}},       {"material.E_inf", {-2, 1, 0}},
      {"material.E_0", {-2, 1, 0}},      {"protocol.t_m", {0, 0, 1}},
      {"Q_pulloff", {0, 1, 0}},          {"t_inc", {0, 0, 1}},
      {"t_pulloff", {0, 0, 1}},          {"t_end", {0, 0, 1}},
      {"Q", {0, 1, 0}},                  {"delta", {1, 0, 0}},
      {"t", {0, 0, 1}},                  {"a", {1, 0, 0}},
  };
  char b[512];
  ESC(b, key ? key : "");
  if (u && u[0] && u[1] && u[2] && key)
    for (size_t k = 0; k < sizeof dims / sizeof dims[0]; k++)
      if (strcmp(key, dims[k].key) == 0) {
        char unit[64];
        compose_unit(unit, sizeof unit, u, dims[k].e);
        if (unit[0]) snprintf(buf, n, "%s [%s]", b, unit);
        else snprintf(buf, n, "%s [-]", b);
        return 1;
      }
  snprintf(buf, n, "%s", b);
  return 0;
}
