/* stability.c: where methods fail. A grid over rho, eps1 and pbar_c (Schapery, standard solid)
 * plus a 20-term Prony spectrum over 12 decades; for each point and method: whether it met its
 * tolerance (1e-6 in t_inc, t_end on the unloading clock and Q_off) against the independent
 * CVODE point-by-point reference (setae/reference.h, rtol 1e-12), at what cost, or how it failed.
 * Usage: setae_stability SRC_DIR OUT_CSV. Progress on stderr. Writes one row per (point, method). */
#define _POSIX_C_SOURCE 200809L
#include <gsl/gsl_math.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "baselines.h"
#include "setae/error.h"
#include "setae/io.h"
#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/reference.h"
#include "setae/scene.h"
#include "setae/solver.h"

static double cpu_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static const double K = 0.02, R = 3.0, D = 0.05, TOL = 1e-6;

typedef struct {
  int ok;
  double t_inc, Q_off, t_end;
  double x_inc, x_end; /* t_inc, t_end on the unloading clock t - t_m */
  long steps;
  char msg[200];
} res_t;

static void ida(const setae_scene *sc, double rtol, res_t *r) {
  setae_solver *sv = NULL;
  const double to[1] = {0};
  int st = setae_solver_create(sc, &sv);
  st = st ? st : setae_solver_set_rtol(sv, rtol);
  st = st ? st : setae_solver_set_output_times(sv, 1, to);
  st = st ? st : setae_solver_run(sv);
  r->ok = st == 0;
  snprintf(r->msg, sizeof r->msg, "%s", st ? (sv ? setae_solver_message(sv) : setae_strerror(st)) : "");
  if (!st) {
    const setae_summary *S = setae_solver_summary(sv);
    r->t_inc = S->t_inc;
    r->Q_off = S->Q_pulloff;
    r->t_end = S->t_end;
    r->x_inc = S->dt_inc;
    r->x_end = S->dt_end;
    r->steps = S->steps;
  }
  setae_solver_free(&sv);
}

static double err3(const res_t *r, const res_t *ref) {
  /* times on the unloading clock t - t_m (setae and the reference report it exactly) */
  double e = fabs(r->x_inc - ref->x_inc) / fabs(ref->x_end);
  e = fmax(e, fabs(r->x_end - ref->x_end) / fabs(ref->x_end));
  /* Q_off relative to max(|Q_off|, pi k R delta00^2): Q is a small difference of terms of that
   * size, so its error is absolute on that scale (as in test_validation_schapery) */
  e = fmax(e, fabs(r->Q_off - ref->Q_off) / fmax(fabs(ref->Q_off), M_PI * K * R * D * D));
  return e;
}

static void row(FILE *f, const char *mat, double rho, double eps1, double pc, const char *method,
                const res_t *r, const res_t *ref, double cpu) {
  double e = r->ok ? err3(r, ref) : NAN;
  const char *status = !r->ok ? "failed" : (e <= TOL ? "met" : "tolerance not met");
  fprintf(f, "%s,%.3g,%.3g,%.3g,%s,%.3g,%.6g,%ld,%s,\"%s\"\n", mat, rho, eps1, pc, method, e, cpu,
          r->steps, status, r->msg);
  fflush(f);
  fprintf(stderr, "%s rho %.3g eps1 %.3g pbar_c %.3g %-8s %-18s err %.2e cpu %.3g s %s\n", mat, rho,
          eps1, pc, method, status, e, cpu, r->msg);
}

/* a baseline run of one output time */
static void bl_outputs(bl_result *br, const double *tout, double *Q, double *a) {
  memset(br, 0, sizeof *br);
  br->nout = 1;
  br->tout = tout;
  br->Q = Q;
  br->a = a;
}

/* a baseline's result as a row (times also on the unloading clock, from its absolute times) */
static void from_bl(const bl_result *br, double t_m, res_t *r) {
  r->ok = br->status == 0;
  r->t_inc = br->t_inc;
  r->Q_off = br->Q_off;
  r->t_end = br->t_end;
  r->x_inc = br->t_inc - t_m;
  r->x_end = br->t_end - t_m;
  r->steps = br->steps;
  snprintf(r->msg, sizeof r->msg, "%s", br->msg);
}

static void point(FILE *f, const char *mname, const setae_material *m, double eps1, double pcbar) {
  const double tau = 1.0, t_m = 10 * tau, V = D / (eps1 * tau);
  setae_scene *sc = NULL;
  setae_protocol *p = NULL;
  setae_scene_create(&sc);
  setae_scene_set_material(sc, m);
  setae_scene_set_winkler(sc, K);
  setae_scene_set_sphere(sc, R);
  setae_protocol_create_step_hold_retract(SETAE_CONTROL_DISPLACEMENT, D, t_m, V, &p);
  setae_scene_set_protocol(sc, p);
  setae_scene_set_adhesion_schapery(sc, pcbar * K * D);
  res_t ref, r;
  memset(&ref, 0, sizeof ref);
  {
    setae_reference rf = {m, K, R, D, t_m, V, 1, pcbar * K * D, 1e-12};
    setae_reference_events ev;
    ref.ok = setae_reference_solve(&rf, &ev) == 0;
    ref.t_inc = ev.t_inc;
    ref.Q_off = ev.Q_pulloff;
    ref.t_end = ev.t_end;
    ref.x_inc = ev.x_inc;
    ref.x_end = ev.x_end;
    snprintf(ref.msg, sizeof ref.msg, "%s", ref.ok ? "" : "reference (CVODE) failed");
  }
  const double rho = setae_material_rho(m);
  if (!ref.ok) {
    fprintf(f, "%s,%.3g,%.3g,%.3g,reference,nan,nan,0,failed,\"%s\"\n", mname, rho, eps1, pcbar, ref.msg);
    setae_protocol_free(&p);
    setae_scene_free(&sc);
    return;
  }
  double c0 = cpu_now();
  ida(sc, 1e-8, &r);
  row(f, mname, rho, eps1, pcbar, "ida", &r, &ref, cpu_now() - c0);
  bl_scene bs = {setae_material_nterms(m), setae_material_g(m), setae_material_tau(m),
                 setae_material_h(m), setae_material_theta(m), rho, K, R, D, t_m, V, 1, NAN,
                 pcbar * K * D};
  double tout[1] = {t_m};
  double Qo[1], ao[1];
  bl_result br;
  bl_outputs(&br, tout, Qo, ao);
  c0 = cpu_now();
  bl_explicit(&bs, 1e-8, ref.t_end + 0.02 * (ref.t_end - t_m), &br);
  from_bl(&br, t_m, &r);
  row(f, mname, rho, eps1, pcbar, "explicit", &r, &ref, cpu_now() - c0);
  bl_outputs(&br, tout, Qo, ao);
  c0 = cpu_now();
  bl_volterra(&bs, 4096, ref.t_end + 0.02 * (ref.t_end - t_m), &br);
  from_bl(&br, t_m, &r);
  row(f, mname, rho, eps1, pcbar, "volterra", &r, &ref, cpu_now() - c0);
  setae_protocol_free(&p);
  setae_scene_free(&sc);
}

int main(int argc, char **argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: setae_stability SRC_DIR OUT_CSV\n");
    return 2;
  }
  FILE *f = fopen(argv[2], "w");
  if (!f) {
    perror(argv[2]);
    return 2;
  }
  bl_set_max_steps(2000000); /* a failure after 2e6 steps is reported, not waited for */
  fprintf(f, "material,rho,eps1,pbar_c,method,err,cpu_s,steps,status,message\n");
  const double rhos[] = {1e-3, 0.1, 0.999}, eps1s[] = {1e-6, 1e-3, 1, 1e3}, pcs[] = {1e-3, 1, 1e3};
  for (int a = 0; a < 3; a++) {
    setae_material *m = NULL;
    setae_material_create_standard_solid(rhos[a], 1.0, &m);
    for (int b = 0; b < 4; b++)
      for (int c = 0; c < 3; c++) point(f, "standard_solid", m, eps1s[b], pcs[c]);
    setae_material_free(&m);
  }
  char path[1024], err[512];
  snprintf(path, sizeof path, "%s/models/materials/broad_20term.ini", argv[1]);
  setae_material *m = NULL;
  if (setae_material_load(path, &m, err, sizeof err)) {
    fprintf(stderr, "%s\n", err);
    return 2;
  }
  /* the explicit method cannot step past the 1e-8 s relaxation time: a smaller budget shows the
   * same failure sooner */
  bl_set_max_steps(200000);
  for (int b = 1; b < 4; b++)
    for (int c = 0; c < 3; c++) point(f, "broad_20term", m, eps1s[b], pcs[c]);
  setae_material_free(&m);
  fclose(f);
  return 0;
}
