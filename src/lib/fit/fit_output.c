/* fit_output.c: the fitted Prony series as a setae material file, through an output transaction. */
#include <math.h>
#include <stdio.h>

#include "setae/error.h"
#include "setae/fit.h"

typedef struct {
  const setae_fit_result *r;
  const char *comment;
} material_file;

/* writes one comma-separated list "key = v1, v2, ..." (5 values per line, continued indented) */
static int write_list(FILE *f, const char *key, size_t n, const double v[]) {
  int bad = fprintf(f, "%s =", key) < 0;
  for (size_t j = 0; j < n && !bad; j++)
    bad |= fprintf(f, "%s%s%.17g", j ? "," : "", j && j % 5 == 0 ? "\n   " : " ", v[j]) < 0;
  bad |= fputs("\n", f) == EOF;
  return bad;
}

static int write_material(FILE *f, const void *ctx, char *err, size_t errlen) {
  const material_file *mf = ctx;
  const setae_fit_result *r = mf->r;
  char b[1024];
  int bad = 0;
  if (mf->comment) bad |= fprintf(f, "# %s\n", setae_escape(b, sizeof b, mf->comment)) < 0;
  if (r->misfit)
    bad |= fprintf(f, "# misfit: the residuals are systematic (runs test z = %.3g, lag-1 "
                      "autocorrelation %.3g): these terms do not describe the data\n",
                   r->runs_z, r->lag1_autocorr) < 0;
  bad |= fprintf(f,
                 "# Prony series fitted by 'setae material fit' (NNLS on log-spaced times, then a\n"
                 "# trust-region refinement): %zu term%s, RMS relative error %.3g.\n"
                 "# Psi(t) = E(t)/E_inf = 1 + sum g_i exp(-t/tau_i); tau in s.\n"
                 "# E_inf = %.10g Pa, E_0 = %.10g Pa (E = E_inf Psi).\n"
                 "[material]\nmodel = prony\n",
                 r->n, r->n == 1 ? "" : "s", r->rms, r->E_inf, r->E_0) < 0;
  /* issue 21: the modulus with its units, so that a scene takes it by [material] file = */
  if (r->n) {
    bad |= write_list(f, "g", r->n, r->g);
    bad |= write_list(f, "tau", r->n, r->tau);
  } else {
    /* a purely elastic fit: one term of weight 0 is dropped by the reader's material */
    bad |= fputs("g = 0\ntau = 1\n", f) == EOF;
  }
  bad |= fprintf(f, "E_inf = %.17g\n\n[units]\ntime = s\nstress = Pa\n", r->E_inf) < 0;
  if (bad) snprintf(err, errlen, "cannot write the material file");
  return bad ? SETAE_ERR_IO : SETAE_OK;
}

int setae_fit_output_add(setae_output *o, const char *path, const setae_fit_result *r,
                         const char *comment, char *err, size_t errlen) {
  if (!o || !path || !r) return SETAE_ERR_INVALID;
  material_file mf = {r, comment};
  return setae_output_add(o, path, write_material, &mf, err, errlen);
}
