/* test_fit_data_formats.c (issue 21): setae_fit_data_load_nu on the files that instruments and
 * pyvisco write: tab and ';' separators, E'/E''/E_stor/E_loss, G'/G'' with E = 2(1 + nu) G,
 * tan_delta with E' or |E*|, a units row, extra columns ignored by name, frequencies in
 * decreasing order. Expected values are the conversions by hand (2 pi f, 1e6 for MPa, 3 G for
 * nu = 0.5, E' = |E*|/sqrt(1 + tan^2)); errors are FILE:LINE: column NAME: ... lines. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "setae/error.h"
#include "setae/fit.h"

static char path[64];

static void put(const char *text) {
  FILE *f = fopen(path, "w");
  if (f) {
    fputs(text, f);
    fclose(f);
  }
}

static const double twopi = 6.283185307179586;

static void good(void) {
  char err[1024] = "";
  setae_fit_data d;
  /* pyvisco-like: ';' separators, shear moduli in MPa from a units row, decreasing f, extras */
  put("Temp;f;G';G'';tan_delta\nC;Hz;MPa;MPa;-\n25;100;2;0.5;0.25\n25;10;1;0.25;0.25\n"
      "25;1;0.5;0.1;0.2\n");
  int st = setae_fit_data_load_nu(path, NULL, 0.5, &d, err, sizeof err);
  CHECK(st == SETAE_OK);
  if (!st) {
    CHECK(d.kind == SETAE_FIT_DYNAMIC && d.n == 3 && d.shear == 1);
    CHECK_CLOSE(d.x[0], twopi * 1, 1e-15);
    CHECK_CLOSE(d.x[2], twopi * 100, 1e-15);
    CHECK_CLOSE(d.E[0], 3 * 0.5e6, 1e-15);
    CHECK_CLOSE(d.E2[0], 3 * 0.1e6, 1e-15);
    CHECK_CLOSE(d.E[2], 3 * 2e6, 1e-15);
    CHECK(d.line[0] == 5 && d.line[2] == 3);
    CHECK(!strcmp(d.columns, "f,G',G''") && !strcmp(d.ignored, "Temp,tan_delta"));
    setae_fit_data_clear(&d);
  } else {
    fprintf(stderr, "%s\n", err);
  }
  /* tab separators, E' and tan_delta, suffix units, an extra column */
  put("f[Hz]\tstrain\tE'[kPa]\ttan_delta\n1\t0.01\t10\t0.5\n2\t0.01\t20\t0.25\n");
  st = setae_fit_data_load_nu(path, NULL, NAN, &d, err, sizeof err);
  CHECK(st == SETAE_OK);
  if (!st) {
    CHECK(d.n == 2 && !d.shear);
    CHECK_CLOSE(d.E[1], 20e3, 1e-15);
    CHECK_CLOSE(d.E2[1], 5e3, 1e-15);
    setae_fit_data_clear(&d);
  } else {
    fprintf(stderr, "%s\n", err);
  }
  /* |E*| and tan_delta, omega in rad/s, the names quoted */
  put("\"omega\",\"|E*|\",\"tan_delta\"\nrad/s,Pa,1\n1,5,0.75\n3,10,1\n");
  st = setae_fit_data_load_nu(path, NULL, NAN, &d, err, sizeof err);
  CHECK(st == SETAE_OK);
  if (!st) {
    CHECK_CLOSE(d.x[0], 1, 0);
    CHECK_CLOSE(d.E[0], 4, 1e-15); /* 5/sqrt(1 + 0.5625) = 5/1.25 */
    CHECK_CLOSE(d.E2[0], 3, 1e-15);
    setae_fit_data_clear(&d);
  } else {
    fprintf(stderr, "%s\n", err);
  }
  /* an ignored first column holding text: its rows are data, not a units row */
  put("sample,f,E',E''\nS1,1,2,3\nS1,2,3,4\n");
  st = setae_fit_data_load_nu(path, NULL, NAN, &d, err, sizeof err);
  CHECK(st == SETAE_OK && d.n == 2 && !strcmp(d.ignored, "sample"));
  if (!st) setae_fit_data_clear(&d);
  else fprintf(stderr, "%s\n", err);
  /* pyvisco's frequency master curve names, and its relaxation names */
  put("f,E_stor,E_loss\nHz,MPa,MPa\n1,2,1\n10,3,1\n");
  st = setae_fit_data_load_nu(path, NULL, NAN, &d, err, sizeof err);
  CHECK(st == SETAE_OK && d.n == 2 && fabs(d.E[1] - 3e6) < 1e-6);
  if (!st) setae_fit_data_clear(&d);
  put("t,E_relax\ns,MPa\n10,2\n1,3\n0.1,4\n");
  st = setae_fit_data_load_nu(path, NULL, NAN, &d, err, sizeof err);
  CHECK(st == SETAE_OK && d.kind == SETAE_FIT_RELAXATION && d.n == 3 && d.x[0] == 0.1 &&
        d.E[0] == 4e6);
  if (!st) setae_fit_data_clear(&d);
}

static void bad(const char *text, double nu, int status, const char *want) {
  char err[1024] = "";
  setae_fit_data d;
  put(text);
  int st = setae_fit_data_load_nu(path, NULL, nu, &d, err, sizeof err);
  char head[128];
  snprintf(head, sizeof head, "%s:", path);
  int ok = st == status && !strncmp(err, head, strlen(head)) && strstr(err, want) &&
           !strchr(err, '\n');
  if (!ok) fprintf(stderr, "want '%s' (status %d), got %d '%s'\n", want, status, st, err);
  CHECK(ok);
  if (!st) setae_fit_data_clear(&d);
}

int main(void) {
  snprintf(path, sizeof path, "/tmp/setae_fitfmt_XXXXXX");
  int fd = mkstemp(path);
  if (fd < 0) return 1;
  close(fd);
  good();
  bad("f,G',G''\n1,2,3\n", NAN, SETAE_ERR_INVALID, ":1: column G': expected --nu");
  bad("f,E',E''\n1,2,3\n", 0.3, SETAE_ERR_INVALID, ":1: column E': --nu converts shear");
  bad("f,E',G''\n1,2,3\n", 0.3, SETAE_ERR_PARSE, ":1: column G'': expected moduli of one kind");
  bad("f;E';E''\nHz;psi;MPa\n1;2;3\n", NAN, SETAE_ERR_PARSE,
      ":2: column E': expected the unit [Pa], [kPa], [MPa] or [GPa] in the units row, got 'psi'");
  bad("f;E'[kPa];E''\nHz;MPa;MPa\n1;2;3\n", NAN, SETAE_ERR_PARSE,
      ":2: column E': expected the unit [kPa] of the header, got 'MPa'");
  bad("f\tE'\tE''\n10\t2\t3\n5\t2\t3\n7\t2\t3\n", NAN, SETAE_ERR_PARSE,
      ":4: column f: expected a value smaller than the one on line 3 (f strictly decreasing)");
  bad("f,E'\n1,2\n", NAN, SETAE_ERR_PARSE, ":1: column 3: expected the header");
  bad("f,T,E',tan_delta\n1,x,2,0\n", NAN, SETAE_ERR_PARSE,
      ":2: column tan_delta: expected a loss factor > 0, got '0'");
  bad("f,T,E',E''\n1,x,2\n", NAN, SETAE_ERR_PARSE, ":2: column E'': expected a modulus > 0, got '' (missing)");
  remove(path);
  CHECK_DONE();
}
