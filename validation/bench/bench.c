/* bench.c: work-precision benchmark of setae's IDA solver against two baselines (direct Volterra,
 * explicit rk8pd) on the reference scenes; writes validation/work-precision.csv.
 * Usage: setae_bench SRC_DIR OUT_CSV [REPEATS]. Progress on stderr. Not a test. */
#define _POSIX_C_SOURCE 200809L
#include <gsl/gsl_math.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "baselines.h"
#include "setae/error.h"
#include "setae/exact.h"
#include "setae/io.h"
#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/scene.h"
#include "setae/solver.h"

#define NOUT 101

typedef struct {
  const char *name;
  const char *scene;    /* scene file, relative to SRC_DIR */
  const char *material; /* material file replacing the scene's, or NULL */
  int baselines;        /* 1: a displacement step with SLP or Schapery on a Winkler foundation */
} bench_scene;

static const bench_scene SCENES[] = {
    {"winkler_slp", "models/winkler_slp.ini", NULL, 1},
    {"schapery_standard_solid", "models/schapery_winkler.ini", NULL, 1},
    {"schapery_prony10", "models/schapery_winkler.ini", "models/materials/acrylic_psa_10term.ini", 1},
    {"schapery_prony20", "models/schapery_winkler.ini", "models/materials/broad_20term.ini", 1},
    {"force_creep", "models/fibrillar_force_creep.ini", NULL, 0},
};

static double cpu_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

typedef struct {
  double t_inc, Q_off, t_end;
  double Q[NOUT], a[NOUT];
  long steps, res, jac, events;
  int ok;
  char msg[200];
} run_out;

/* One IDA run at rtol with outputs at tout[]; form 0: setae's choice (but IDA on the unloading); 1: the moment states for
 * the Schapery memory (the formulation setae used before the closed form); 2: the closed form
 * without merging fast Prony terms. */
static void run_ida_form(const setae_scene *sc, double rtol, const double *tout, int form,
                         run_out *o) {
  setae_solver *sv = NULL;
  int st = setae_solver_create(sc, &sv);
  st = st ? st : setae_solver_set_rtol(sv, rtol);
  st = st ? st : setae_solver_set_closed_form_unloading(sv, form != 1);
  /* IDA on every stage: the closed-form Schapery unloading solved point by point without IDA
   * (setae's default since issue 12) is measured by validation/bench/throughput.c */
  st = st ? st : setae_solver_set_direct_unloading(sv, 0);
  st = st ? st : (form == 2 ? setae_solver_set_merge_tol(sv, 0.0) : 0);
  o->steps = o->res = o->jac = o->events = 0;
  st = st ? st : setae_solver_set_output_times(sv, NOUT, tout);
  st = st ? st : setae_solver_set_event_rows(sv, 0);
  st = st ? st : setae_solver_run(sv);
  o->ok = st == SETAE_OK;
  if (!o->ok) {
    snprintf(o->msg, sizeof o->msg, "%s", sv ? setae_solver_message(sv) : setae_strerror(st));
    setae_solver_free(&sv);
    return;
  }
  const setae_summary *S = setae_solver_summary(sv);
  o->t_inc = S->t_inc;
  o->Q_off = S->Q_pulloff;
  o->t_end = S->t_end;
  o->steps = S->steps;
  o->res = S->residual_evals;
  o->jac = S->jac_evals;
  o->events = S->events;
  const setae_row *r = setae_solver_rows(sv);
  size_t nr = setae_solver_nrows(sv);
  for (size_t k = 0; k < NOUT; k++) {
    o->Q[k] = k < nr ? r[k].Q : NAN;
    o->a[k] = k < nr ? r[k].a : NAN;
  }
  setae_solver_free(&sv);
}

static double relerr(double x, double ref) {
  if (isnan(ref) && isnan(x)) return 0;
  return fabs(x - ref) / fabs(ref);
}

/* max-norm curve error over the output times: Q relative to max |Q_ref|, and the contact area
 * a^2 relative to max a_ref^2 (a itself has a square-root end at t_end, where a time error of
 * 1e-12 is a radius error of 1e-6) */
static double curve_err(const run_out *o, const run_out *ref) {
  double qm = 0, am = 0, e = 0;
  for (int k = 0; k < NOUT; k++) {
    qm = fmax(qm, fabs(ref->Q[k]));
    am = fmax(am, ref->a[k] * ref->a[k]);
  }
  for (int k = 0; k < NOUT; k++) {
    e = fmax(e, fabs(o->Q[k] - ref->Q[k]) / qm);
    e = fmax(e, fabs(o->a[k] * o->a[k] - ref->a[k] * ref->a[k]) / am);
  }
  return e;
}

static void write_row(FILE *f, const char *scene, const char *method, double rtol, const run_out *o,
                      const run_out *ref, double cpu) {
  if (!o->ok) {
    fprintf(f, "%s,%s,%.3g,nan,nan,nan,nan,%.6g,%ld,%ld,%ld,\"failed: %s\",%ld\n", scene, method,
            rtol, cpu, o->steps, o->res, o->jac, o->msg, o->events);
    return;
  }
  fprintf(f, "%s,%s,%.3g,%.4g,%.4g,%.4g,%.4g,%.6g,%ld,%ld,%ld,ok,%ld\n", scene, method, rtol,
          relerr(o->t_inc, ref->t_inc), relerr(o->Q_off, ref->Q_off), relerr(o->t_end, ref->t_end),
          curve_err(o, ref), cpu, o->steps, o->res, o->jac, o->events);
}

/* the baseline scene description of a setae scene (Winkler-type, displacement step) */
static void to_bl(const setae_scene *sc, bl_scene *b) {
  const setae_material *m = setae_scene_material(sc);
  const setae_protocol *p = setae_scene_protocol(sc);
  b->n = setae_material_nterms(m);
  b->g = setae_material_g(m);
  b->tau = setae_material_tau(m);
  b->h = setae_material_h(m);
  b->theta = setae_material_theta(m);
  b->rho = setae_material_rho(m);
  b->k_inf = setae_scene_k_inf(sc);
  b->R = setae_scene_R(sc);
  b->delta00 = setae_protocol_knot_values(p)[0];
  b->t_m = setae_protocol_t_unload(p);
  b->V = setae_protocol_retract_speed(p);
  b->schapery = setae_scene_adhesion(sc) == SETAE_ADHESION_SCHAPERY;
  b->dl_max = setae_scene_dl_max(sc);
  b->p_c = setae_scene_p_c(sc);
}

static void from_bl(const bl_result *r, run_out *o) {
  o->ok = r->status == 0;
  snprintf(o->msg, sizeof o->msg, "%s", r->msg);
  o->t_inc = r->t_inc;
  o->Q_off = r->Q_off;
  o->t_end = r->t_end;
  o->steps = r->steps;
  o->res = r->rhs_evals;
  o->jac = 0;
  o->events = !isnan(r->t_inc) + !isnan(r->t_end); /* incubation end and detachment located */
}

int main(int argc, char **argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: setae_bench SRC_DIR OUT_CSV [REPEATS [SCENE [ida]]]\n");
    return 2;
  }
  const char *src = argv[1];
  const int reps = argc > 3 ? atoi(argv[3]) : 5;
  bl_set_max_steps(2000000); /* an explicit run past 2e6 steps is reported as failed */
  FILE *f = fopen(argv[2], "w");
  if (!f) {
    perror(argv[2]);
    return 2;
  }
  fprintf(f, "scene,method,rtol,err_tinc,err_qoff,err_tend,err_curve,cpu_s,steps,residual_evals,"
             "jac_evals,status,events\n");
  const double rtols[] = {1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12};
  const int nrt = (int)(sizeof rtols / sizeof *rtols);
  for (size_t si = 0; si < sizeof SCENES / sizeof *SCENES; si++) {
    const bench_scene *B = &SCENES[si];
    if (argc > 4 && strcmp(argv[4], B->name)) continue; /* one scene only */
    const int ida_only = argc > 5 && !strcmp(argv[5], "ida");
    char path[1024], err[1024];
    setae_scene *sc = NULL;
    snprintf(path, sizeof path, "%s/%s", src, B->scene);
    if (setae_scene_load(path, &sc, err, sizeof err)) {
      fprintf(stderr, "%s\n", err);
      return 2;
    }
    if (B->material) {
      setae_material *m = NULL;
      snprintf(path, sizeof path, "%s/%s", src, B->material);
      if (setae_material_load(path, &m, err, sizeof err) || setae_scene_set_material(sc, m)) {
        fprintf(stderr, "%s\n", err);
        return 2;
      }
      setae_material_free(&m);
    }
    /* reference: IDA at rtol 1e-13 (its self-convergence against 1e-12 is written too); for
     * the SLP scene the closed form of Section 2 */
    double tout[NOUT];
    run_out ref, ref12, o;
    {
      setae_solver *sv = NULL;
      setae_solver_create(sc, &sv);
      setae_solver_set_rtol(sv, 1e-13);
      setae_solver_set_closed_form_unloading(sv, 0);
      if (setae_solver_run(sv)) {
        fprintf(stderr, "%s: reference failed: %s\n", B->name, setae_solver_message(sv));
        return 2;
      }
      double tend = setae_solver_summary(sv)->t_end;
      setae_solver_free(&sv);
      /* NOUT equally spaced times inside (0, t_end), off both ends */
      for (int k = 0; k < NOUT; k++) tout[k] = tend * (k + 0.5) / NOUT;
    }
    /* the reference: the internal-variable formulation (moment states for the Schapery memory,
     * no closed forms on unloading, no merging), a different method from setae's default */
    fprintf(stderr, "%s: reference (IDA, internal variables, rtol 1e-13)\n", B->name);
    run_ida_form(sc, 1e-13, tout, 1, &ref);
    run_ida_form(sc, 1e-12, tout, 1, &ref12);
    if (!strcmp(B->name, "winkler_slp")) {
      const setae_material *m = setae_scene_material(sc);
      const setae_protocol *p = setae_scene_protocol(sc);
      setae_exact_winkler_slp ex = {setae_material_nterms(m), setae_material_g(m), setae_material_tau(m),
                                    setae_scene_k_inf(sc), setae_scene_R(sc),
                                    setae_protocol_knot_values(p)[0], setae_protocol_t_unload(p),
                                    setae_protocol_retract_speed(p), setae_scene_dl_max(sc)};
      setae_exact_winkler_slp_events ev;
      char emsg[600];
      const int est = setae_exact_winkler_slp_solve_rtol(&ex, 1e-12, &ev, emsg, sizeof emsg);
      if (est) { /* refused (its digits bound): reported, never a reference */
        fprintf(stderr, "%s: the exact solution: %s\n", B->name, emsg);
        exit(1);
      }
      ref.t_inc = ev.t_inc;
      ref.Q_off = ev.Q_pulloff;
      ref.t_end = ev.t_end;
      for (int k = 0; k < NOUT; k++) {
        ref.Q[k] = setae_exact_winkler_slp_force(&ex, tout[k] > 0 ? tout[k] : 1e-300);
        ref.a[k] = setae_exact_winkler_slp_radius(&ex, tout[k] > 0 ? tout[k] : 1e-300);
      }
      fprintf(stderr, "%s: reference replaced by the exact solution\n", B->name);
    }
    write_row(f, B->name, "reference_selfconv", 1e-12, &ref12, &ref, NAN);
    /* IDA, and for the Schapery scenes also IDA with the moment states (what the closed form
     * gains) */
    const int nf = setae_scene_adhesion(sc) == SETAE_ADHESION_SCHAPERY ? 3 : 1;
    /* the variants are interleaved within each repetition, so that a change of the machine's
     * load over the run does not favour one of them */
    const int forms[3] = {0, 2, 1};
    const char *fname[3] = {"ida", "ida_nomerge", "ida_moments"};
    run_out *oo = malloc(3 * sizeof *oo);
    double *cpu = malloc(3 * (size_t)reps * sizeof *cpu);
    if (!oo || !cpu) return 2;
    for (int ir = 0; ir < nrt; ir++) {
      int nr[3] = {0, 0, 0};
      for (int r = 0; r < reps; r++)
        for (int fi = 0; fi < nf; fi++) {
          if (nr[fi] && cpu[fi * reps + nr[fi] - 1] > 1.0) continue; /* slow runs: fewer repeats */
          double c0 = cpu_now();
          run_ida_form(sc, rtols[ir], tout, forms[fi], &oo[fi]);
          cpu[fi * reps + nr[fi]++] = cpu_now() - c0;
        }
      for (int fi = 0; fi < nf; fi++) {
        double *c = cpu + fi * reps;
        qsort(c, (size_t)nr[fi], sizeof *c, cmp_double);
        write_row(f, B->name, fname[fi], rtols[ir], &oo[fi], &ref, c[nr[fi] / 2]);
        fprintf(stderr, "%s: %s rtol %.0e: %.3g ms\n", B->name, fname[fi], rtols[ir],
                1e3 * c[nr[fi] / 2]);
      }
    }
    o = oo[0];
    free(oo);
    free(cpu);
    /* baselines */
    if (B->baselines && !ida_only) {
      bl_scene bs;
      to_bl(sc, &bs);
      const double t_final = ref.t_end * 1.02;
      for (int ir = 0; ir < nrt; ir++) {
        bl_result br;
        memset(&br, 0, sizeof br);
        br.nout = NOUT;
        br.tout = tout;
        br.Q = o.Q;
        br.a = o.a;
        double c0 = cpu_now();
        bl_explicit(&bs, rtols[ir], t_final, &br);
        double c = cpu_now() - c0;
        from_bl(&br, &o);
        write_row(f, B->name, "explicit", rtols[ir], &o, &ref, c);
        fprintf(stderr, "%s: explicit rtol %.0e: %.3g ms %s\n", B->name, rtols[ir], 1e3 * c,
                o.ok ? "" : o.msg);
        if (c > 20.0) break; /* too slow to go on */
      }
      for (size_t N = 64; N <= 16384; N *= 2) {
        bl_result br;
        memset(&br, 0, sizeof br);
        br.nout = NOUT;
        br.tout = tout;
        br.Q = o.Q;
        br.a = o.a;
        double c0 = cpu_now();
        bl_volterra(&bs, N, t_final, &br);
        double c = cpu_now() - c0;
        from_bl(&br, &o);
        write_row(f, B->name, "volterra", 1.0 / (double)N, &o, &ref, c);
        fprintf(stderr, "%s: volterra N %zu: %.3g ms %s\n", B->name, N, 1e3 * c, o.ok ? "" : o.msg);
        if (c > 20.0) break;
      }
    }
    setae_scene_free(&sc);
  }
  fclose(f);
  return 0;
}
