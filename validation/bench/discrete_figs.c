/* discrete_figs.c: the backing, pull-off and contact-edge figures of the discrete pillar-array
 * engine (issue 10; a program, not a test). One scene (discrete_common.h: standard solid,
 * sphere R = (0.8 r)^2 / 2, step-hold-retract, Schapery law with P_c = 0.3, N ~ 500 pillars)
 * with backing none, halfspace and layer (H = 10 b), IDA at rtol 1e-8. Per backing a first run
 * gives t_m, t_pulloff and t_end; the second run writes Q(t), n_attached(t) on 400 times in
 * [0, 1.02 t_end] plus the event rows, and pillar snapshots at t_m and t_pulloff.
 * Writes, in the directory argv[1] (default validation):
 *   discrete_backing.csv    backing,t,delta,a,Q,n_attached,is_event
 *   discrete_pillars.csv    backing,which(t_m|t_pulloff),t,x,y,r,P,delta,state
 *   discrete_edge.csv       r, P_uniform = (E/c0)(delta0 - f(r)) Psi(t_m) (the homogenized
 *                           pressure times A_e: every pillar alike, eqs. 11-12 for c0)
 *   discrete_figs_summary.csv  backing,N,t_m,Q_m,t_inc,t_pulloff,Q_pulloff,t_end,wall_s
 * Usage: setae_discrete_figs [DIR] [N = 500]. Progress on stderr. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "discrete_common.h"
#include "setae/error.h"
#include "setae/material.h"

static FILE *open_in(const char *dir, const char *name) {
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  FILE *f = fopen(path, "w");
  if (!f) fprintf(stderr, "cannot write %s\n", path);
  return f;
}

int main(int argc, char **argv) {
  const char *dir = argc > 1 ? argv[1] : "validation";
  double n = argc > 2 ? atof(argv[2]) : 500;
  const double Pc = 0.3, H = 10 * DB_B;
  double radius = db_radius_for_n(n), R = db_sphere_for_radius(radius);
  FILE *fb = open_in(dir, "discrete_backing.csv"), *fp = open_in(dir, "discrete_pillars.csv");
  FILE *fe = open_in(dir, "discrete_edge.csv"), *fs = open_in(dir, "discrete_figs_summary.csv");
  if (!fb || !fp || !fe || !fs) return 2;
  fprintf(fb, "backing,t,delta,a,Q,n_attached,is_event\n");
  fprintf(fp, "backing,which,t,x,y,r,P,delta,state\n");
  fprintf(fs, "backing,N,radius,R,t_m,Q_m,t_inc,Q_inc,t_pulloff,Q_pulloff,t_end,n_contact_max,"
              "detach_events,largest_avalanche,wall_s\n");
  const setae_backing bks[] = {SETAE_BACKING_NONE, SETAE_BACKING_HALFSPACE, SETAE_BACKING_LAYER};
  double t_m_none = NAN;
  for (size_t ib = 0; ib < 3; ib++) {
    const char *bn = db_backing_name(bks[ib]);
    setae_scene *sc = db_make_scene(bks[ib], H, radius, R, SETAE_ADHESION_SCHAPERY, Pc);
    if (!sc) return 2;
    char msg[400];
    setae_discrete *d = NULL;
    double w;
    db_opts o = {SETAE_DISCRETE_IDA, SETAE_DISCRETE_LINALG_DENSE, 1e-8, 0, 0, NULL, 0, NULL};
    int st = db_run(sc, &o, &d, &w, msg, sizeof msg);
    if (st != SETAE_OK) {
      fprintf(stderr, "%s: first run: %s\n", bn, msg);
      setae_scene_free(&sc);
      continue;
    }
    setae_discrete_summary S = *setae_discrete_get_summary(d);
    setae_discrete_free(&d);
    fprintf(stderr, "%s: N = %zu, t_m = %g, t_pulloff = %g, t_end = %g (%.2f s)\n", bn,
            S.n_pillars, S.t_m, S.t_pulloff, S.t_end, w);
    double tend = isfinite(S.t_end) ? S.t_end : S.t_last;
    enum { NT = 400 };
    double *tt = malloc(NT * sizeof *tt);
    if (!tt) return 2;
    for (int k = 0; k < NT; k++) tt[k] = 1.02 * tend * k / (NT - 1);
    double tp[2] = {S.t_m, S.t_pulloff};
    if (!(tp[1] >= tp[0])) tp[1] = tp[0];
    o.n_out = NT, o.t_out = tt, o.n_pil = 2, o.t_pil = tp;
    st = db_run(sc, &o, &d, &w, msg, sizeof msg);
    free(tt);
    if (st != SETAE_OK) {
      fprintf(stderr, "%s: second run: %s\n", bn, msg);
      setae_scene_free(&sc);
      continue;
    }
    const setae_discrete_summary *S2 = setae_discrete_get_summary(d);
    fprintf(fs, "%s,%zu,%.6g,%.6g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%zu,%zu,%zu,%.3f\n",
            bn, S2->n_pillars, radius, R, S2->t_m, S2->Q_m, S2->t_inc, S2->Q_inc, S2->t_pulloff,
            S2->Q_pulloff, S2->t_end, S2->n_contact_max, S2->detach_events,
            S2->largest_avalanche, w);
    const setae_discrete_row *rw = setae_discrete_rows(d);
    for (size_t k = 0; k < setae_discrete_nrows(d); k++)
      fprintf(fb, "%s,%.10g,%.10g,%.10g,%.10g,%zu,%d\n", bn, rw[k].t, rw[k].delta, rw[k].a,
              rw[k].Q, rw[k].n_attached, rw[k].is_event);
    const setae_pillar_row *pr = setae_discrete_pillar_rows(d);
    size_t np = setae_discrete_npillar_rows(d);
    for (size_t k = 0; k < np; k++)
      fprintf(fp, "%s,%s,%.10g,%.6g,%.6g,%.6g,%.10g,%.10g,%s\n", bn,
              fabs(pr[k].t - tp[0]) <= fabs(pr[k].t - tp[1]) ? "t_m" : "t_pulloff", pr[k].t, pr[k].x, pr[k].y,
              hypot(pr[k].x, pr[k].y), pr[k].P, pr[k].delta, setae_pillar_state_name(pr[k].state));
    if (bks[ib] == SETAE_BACKING_NONE) t_m_none = S2->t_m;
    fflush(fb);
    fflush(fp);
    fflush(fs);
    /* the uniform sharing of the homogenized model at t_m, on a fine radial grid */
    if (bks[ib] == SETAE_BACKING_NONE) {
      const setae_material *m = setae_scene_material(sc);
      double lf = 3.14159265358979323846 * DB_B * DB_B * (1 - DB_NU * DB_NU) / DB_L,
             ls = 2 * DB_B, c0 = 1 / lf + 1 / ls, psi = setae_material_relaxation(m, t_m_none);
      fprintf(fe, "r,P_uniform\n");
      for (int k = 0; k <= 400; k++) {
        double r = radius * k / 400.0, f = r * r / (2 * R);
        if (f > DB_DMAX) break;
        fprintf(fe, "%.6g,%.10g\n", r, DB_E / c0 * (DB_DMAX - f) * psi);
      }
    }
    setae_discrete_free(&d);
    setae_scene_free(&sc);
  }
  fclose(fb);
  fclose(fp);
  fclose(fe);
  fclose(fs);
  return 0;
}
