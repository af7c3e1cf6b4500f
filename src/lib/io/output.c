/* io_output.c: the CSV writer (atomic: temp file + rename) and the key = value summary. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <gsl/gsl_math.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "scene/scene_impl.h"
#include "setae/error.h"
#include "setae/io.h"

/* Opens PATH.tmp for writing; the caller renames it on success. */
static FILE *open_tmp(const char *path, char **tmp, char *err, size_t errlen) {
  size_t len = strlen(path) + 16;
  *tmp = malloc(len);
  if (!*tmp) return NULL;
  snprintf(*tmp, len, "%s.tmp", path);
  FILE *f = fopen(*tmp, "w");
  if (!f) {
    if (err) snprintf(err, errlen, "%s: cannot write: %s", *tmp, strerror(errno));
    free(*tmp);
    *tmp = NULL;
  }
  return f;
}

/* Closes f and renames tmp to path, or removes tmp if anything failed. */
static int finish_tmp(FILE *f, char *tmp, const char *path, int bad, char *err, size_t errlen) {
  if (fclose(f) != 0) bad = 1;
  if (bad || rename(tmp, path) != 0) {
    if (err) snprintf(err, errlen, "%s: cannot write: %s", path, strerror(errno));
    unlink(tmp);
    free(tmp);
    return SETAE_ERR_IO;
  }
  free(tmp);
  return SETAE_OK;
}

int setae_write_csv(const char *path, const setae_solver *s, char *err, size_t errlen) {
  size_t n = setae_solver_nrows(s);
  const setae_row *r = setae_solver_rows(s);
  if (!r) {
    if (err) snprintf(err, errlen, "%s: no results to write", path);
    return SETAE_ERR_STATE;
  }
  char *tmp;
  FILE *f = open_tmp(path, &tmp, err, errlen);
  if (!f) return SETAE_ERR_IO;
  int bad = fprintf(f, "t,delta,a,Q,phase\n") < 0;
  for (size_t k = 0; k < n && !bad; k++)
    bad = fprintf(f, "%.12g,%.12g,%.12g,%.12g,%s\n", r[k].t, r[k].delta, r[k].a, r[k].Q,
                  setae_phase_name(r[k].phase)) < 0;
  return finish_tmp(f, tmp, path, bad, err, errlen);
}

int setae_write_pressure_csv(const char *path, const setae_solver *s, char *err, size_t errlen) {
  const setae_pressure_row *r = setae_solver_pressure(s);
  size_t n = setae_solver_npressure(s);
  if (!setae_solver_summary(s)) {
    if (err) snprintf(err, errlen, "%s: no results to write", path);
    return SETAE_ERR_STATE;
  }
  char *tmp;
  FILE *f = open_tmp(path, &tmp, err, errlen);
  if (!f) return SETAE_ERR_IO;
  int bad = fprintf(f, "t,r,p\n") < 0;
  for (size_t k = 0; k < n && !bad; k++)
    bad = fprintf(f, "%.12g,%.12g,%.12g\n", r[k].t, r[k].r, r[k].p) < 0;
  return finish_tmp(f, tmp, path, bad, err, errlen);
}

static void kv(FILE *f, const char *key, double v) {
  if (isnan(v))
    fprintf(f, "%s = nan\n", key);
  else
    fprintf(f, "%s = %.10g\n", key, v);
}

static void kl(FILE *f, const char *key, long v) { fprintf(f, "%s = %ld\n", key, v); }

/* tau_R for the dimensionless groups: the g-weighted mean relaxation time sum g tau / sum g
 * (equal to tau for the standard solid). */
static double tau_R_of(const setae_material *m) {
  size_t n = setae_material_nterms(m);
  const double *g = setae_material_g(m), *tau = setae_material_tau(m);
  double a = 0, b = 0;
  for (size_t i = 0; i < n; i++) {
    a += g[i] * tau[i];
    b += g[i];
  }
  return b > 0 ? a / b : NAN;
}

void setae_print_summary(FILE *f, const setae_scene *sc, const setae_solver *s) {
  const setae_summary *S = setae_solver_summary(s);
  const setae_protocol *p = sc->protocol;
  const double *vk = setae_protocol_knot_values(p);
  size_t nk = setae_protocol_nknots(p);
  int force = setae_protocol_control(p) == SETAE_CONTROL_FORCE;
  double vmax = 0;
  for (size_t k = 0; k < nk; k++)
    if (vk[k] > vmax) vmax = vk[k];
  /* delta00: the maximum depth, which is the depth at t_m (also under force control) */
  double dmax = force ? S->delta_m : vmax;
  double V = setae_protocol_retract_speed(p);
  double tauR = tau_R_of(sc->material);
  setae_fibrillar_derived fd;
  if (setae_scene_fibrillar(sc, &fd) == SETAE_OK) {
    fprintf(f, "foundation = fibrillar\n");
    kv(f, "E_inf", fd.E_inf);
    kv(f, "lambda_f", fd.lambda_f);
    kv(f, "lambda_s", fd.lambda_s);
    kv(f, "c0", fd.c0);
    kv(f, "A_e", fd.A_e);
    kv(f, "c0bar", fd.c0bar);
  } else {
    fprintf(f, "foundation = winkler\n");
  }
  kv(f, "k_inf", sc->k_inf);
  kv(f, "R", sc->R);
  kl(f, "prony_terms", (long)setae_material_nterms(sc->material));
  kv(f, "rho", setae_material_rho(sc->material));
  kv(f, "tau_R", tauR);
  fprintf(f, "control = %s\n", force ? "force" : "displacement");
  fprintf(f, "protocol = %s\n", setae_protocol_is_step_hold_retract(p) ? "step-hold-retract" : "table");
  kv(f, "Q_max", force ? vmax : NAN);
  kv(f, "delta_max", dmax);
  kv(f, "V", V);
  static const char *law_names[] = {"none", "slp", "pc", "schapery"};
  fprintf(f, "law = %s\n", law_names[sc->adhesion]);
  kv(f, "dl_max", sc->dl_max);
  kv(f, "p_c", sc->p_c);
  kv(f, "Gc", sc->Gc);
  kv(f, "b", sc->b_adh);
  kv(f, "chi", sc->chi);
  /* the dimensionless critical pressure p_c c0bar/(E_inf delta00) = p_c/(k_inf delta00) */
  kv(f, "pc_bar", sc->p_c / (sc->k_inf * dmax));
  kv(f, "eps0", sc->adhesion == SETAE_ADHESION_SLP ? dmax / sc->dl_max : NAN);
  kv(f, "eps1", setae_protocol_is_step_hold_retract(p) ? dmax / (V * tauR) : NAN);
  kv(f, "t_m", S->t_m);
  kv(f, "delta_m", S->delta_m);
  kv(f, "a_m", S->a_m);
  kv(f, "Q_m", S->Q_m);
  fprintf(f, "incubation = %s\n",
          sc->adhesion == SETAE_ADHESION_NONE ? "nan"
          : (isnan(S->t_inc) ? "not ended by the end of the run" : "ended"));
  kv(f, "t_inc", S->t_inc);
  kv(f, "delta_inc", S->delta_inc);
  kv(f, "a_inc", S->a_inc);
  kv(f, "Q_inc", S->Q_inc);
  kv(f, "t_pulloff", S->t_pulloff);
  kv(f, "Q_pulloff", S->Q_pulloff);
  kv(f, "delta_pulloff", S->delta_pulloff);
  kv(f, "a_pulloff", S->a_pulloff);
  fprintf(f, "pulloff_kind = %s\n",
          isnan(S->Q_pulloff) ? "nan" : (S->pulloff_at_kink ? "kink" : "smooth"));
  kv(f, "Qbar_pulloff", S->Q_pulloff / (2 * M_PI * sc->R * dmax * dmax * sc->k_inf));
  kv(f, "t_end", S->t_end);
  kv(f, "delta_end", S->delta_end);
  kv(f, "dt_inc", S->dt_inc);
  kv(f, "dt_pulloff", S->dt_pulloff);
  kv(f, "dt_end", S->dt_end);
  fprintf(f, "detached = %s\n", S->detached ? "yes" : "no");
  /* under force control the run ends where Q can no longer be followed: with law none, at
   * Q -> 0, which is full detachment; nothing is continued past that point */
  fprintf(f, "end = %s\n", S->detached ? (force && !setae_protocol_is_step_hold_retract(p)
                                               ? "detached at Q = 0 (force control cannot follow further)"
                                               : "full detachment")
                                        : "end of protocol or t_stop");
  kv(f, "t_last", S->t_last);
  kv(f, "rtol", setae_scene_rtol(sc));
  /* what the scene needed: the stages taken in closed form and the size of the DAE */
  fprintf(f, "loading_stage = %s\n", S->closed_form_loading ? "closed form" : "integrated");
  fprintf(f, "unloading_stage = %s\n", S->closed_form_unloading
                                              ? "closed forms of X_i, M_i on one ramp; a^2 integrated"
                                              : "internal variables integrated");
  if (sc->adhesion == SETAE_ADHESION_SCHAPERY)
    fprintf(f, "schapery_memory = %s\n",
            S->closed_form_unloading ? "closed form" : "moment states n(n+2)");
  kl(f, "unknowns", (long)S->unknowns);
  if (S->closed_form_unloading) {
    kl(f, "terms_merged", (long)S->terms_merged);
    kv(f, "merge_bound", S->merge_bound);
  }
  kl(f, "steps", S->steps);
  kl(f, "residual_evals", S->residual_evals);
  kl(f, "jac_evals", S->jac_evals);
  kl(f, "nonlin_iters", S->nonlin_iters);
  kl(f, "err_test_fails", S->err_test_fails);
  kl(f, "nonlin_conv_fails", S->nonlin_conv_fails);
  kl(f, "root_evals", S->root_evals);
  kl(f, "events", S->events);
  kl(f, "restarts", S->restarts);
}
