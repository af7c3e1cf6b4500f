/* scratch.h: a scratch directory for the output tests and small file helpers (test-only). The
 * test creates `dir` itself (mkdtemp) and removes it. */
#ifndef SETAE_TEST_SCRATCH_H
#define SETAE_TEST_SCRATCH_H

#include <dirent.h>
#include <stdio.h>
#include <string.h>

static char dir[64];

static const char *at(const char *name) {
  static char buf[4][512];
  static int k;
  k = (k + 1) % 4;
  snprintf(buf[k], sizeof buf[k], "%s/%s", dir, name);
  return buf[k];
}

static int entries(void) {
  DIR *d = opendir(dir);
  int n = 0;
  if (!d) return -1;
  for (struct dirent *e; (e = readdir(d));)
    if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) n++;
  closedir(d);
  return n;
}

static void put(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  if (f) {
    fputs(text, f);
    fclose(f);
  }
}

static int holds(const char *path, const char *text) {
  char b[512] = "";
  FILE *f = fopen(path, "r");
  if (!f) return 0;
  size_t n = fread(b, 1, sizeof b - 1, f);
  fclose(f);
  b[n] = '\0';
  return !strcmp(b, text);
}

#endif
