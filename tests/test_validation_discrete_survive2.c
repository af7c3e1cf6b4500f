/* Issue 18, "the discrete engine must survive ordinary physics", round two:
 *  1. a retraction in which no pillar lets go for a very long time (law pc, P_c = 1e20, no t_stop)
 *     ends: it detaches, with the pull-off of the relaxed elastic limit, and the summary states the
 *     retraction cap t_unload + 100 L/V (L = delta_max + P_c max row sum of |C| / (E rho), from a
 *     compliance built here). Before: IDA_TOO_MUCH_WORK at t ~ 8e10 (here within max_steps 20000);
 *  2. the automatic patch is centred on the punch: an offset by a lattice vector gives the same
 *     Q(t), events and pull-off as the centred punch (dense and FFT), the same pillar count, and
 *     pillar rows in absolute coordinates; an offset by 50 b (half a spacing off the lattice)
 *     keeps the pillar count. Before: the patch grew by the offset (197 -> 1177 pillars);
 *  3. the cost estimate: pillars from pi radius^2/A_e, unknowns, a warning flag past the work
 *     bound, and a dense patch over the machine's memory refused before anything is allocated
 *     (before: the run tried to allocate the N^2 matrix);
 *  4. slp with dl_max = 1e3 delta_max (retraction to delta0 = -1000 with the scale d_s = 1): the run
 *     ends at t_end = t_hold + (delta_max + dl_max)/V exactly, with the pull-off of the relaxed
 *     elastic solution plus the retraction lag V sum g_i tau_i (before the restart step cap of
 *     round one: IDA_ERR_FAIL at t = 10019.6);
 *  5. the summary prints terms_merged, merge_bound and t_cap. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "setae/discrete.h"
#include "setae/error.h"
#include "setae/io.h"
#include "setae/lattice.h"
#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/scene.h"
#include "testkit.h"


static const double E = 1, NU = 0.5, B = 1, L = 4, S = 4;

static setae_scene *scene_of(double R, double x0, double y0, double radius, double V,
                             setae_adhesion_law law, double crit) {
  setae_scene *sc = NULL;
  setae_protocol *p = NULL;
  setae_material *m = NULL;
  int st = setae_scene_create(&sc);
  if (!st) st = setae_material_create_standard_solid(0.5, 1.0, &m);
  if (!st) st = setae_scene_set_material(sc, m);
  if (!st) st = setae_protocol_create_step_hold_retract(SETAE_CONTROL_DISPLACEMENT, 1, 10, V, &p);
  setae_discrete_array da = {{E, NU, B, L, S, SETAE_LATTICE_SQUARE, NAN},
                             {SETAE_BACKING_HALFSPACE, NAN, NU}, radius};
  if (!st) st = setae_scene_set_discrete(sc, &da);
  setae_punch pu = {SETAE_PUNCH_SPHERE, R, NAN, NAN, NAN, x0, y0};
  if (!st) st = setae_scene_set_punch(sc, &pu);
  if (!st) st = setae_scene_set_protocol(sc, p);
  if (!st) {
    switch (law) {
    case SETAE_ADHESION_SLP: st = setae_scene_set_adhesion_slp(sc, crit); break;
    case SETAE_ADHESION_PC: st = setae_scene_set_adhesion_pc_force(sc, crit); break;
    default: st = setae_scene_set_adhesion_none(sc); break;
    }
  }
  if (!st) st = setae_scene_set_output(sc, 2, NAN);
  setae_material_free(&m);
  setae_protocol_free(&p);
  CHECK(st == SETAE_OK);
  if (st) setae_scene_free(&sc);
  return sc;
}

/* C = c0 I + 1/(pi d) off the diagonal on the five sites (0,0), (+-s,0), (0,+-s), built here;
 * z = C^{-1} 1 by symmetry: z_c (centre) and z_o (each outer site) from the 2 x 2 system
 *   (c0) z_c + 4 c1 z_o = 1,   c1 z_c + (c0 + 2 c2 + c3) z_o = 1,
 * c1 = c(s), c2 = c(s sqrt 2), c3 = c(2 s); and the largest row sum of C. */
typedef struct {
  double c0, z_c, z_o, rowmax;
} five_c;
static five_c five_compliance(void) {
  five_c f;
  f.c0 = 1 / (PI * B * B * (1 - NU * NU) / L) + 1 / (2 * B);
  double c1 = 1 / (PI * S), c2 = 1 / (PI * S * sqrt(2.0)), c3 = 1 / (PI * 2 * S);
  double a11 = f.c0, a12 = 4 * c1, a21 = c1, a22 = f.c0 + 2 * c2 + c3;
  double det = a11 * a22 - a12 * a21;
  f.z_c = (a22 - a12) / det;
  f.z_o = (a11 - a21) / det;
  f.rowmax = fmax(f.c0 + 4 * c1, f.c0 + c1 + 2 * c2 + c3);
  return f;
}

static setae_discrete *engine(setae_scene *sc, setae_discrete_linalg la, double rtol,
                              long max_steps, int *st_out) {
  setae_discrete *d = NULL;
  char msg[512];
  int st = setae_discrete_create(sc, &d, msg, sizeof msg);
  if (st) fprintf(stderr, "create: %s\n", msg);
  if (!st) st = setae_discrete_set_linalg(d, la);
  if (!st) st = setae_discrete_set_rtol(d, rtol);
  if (!st && max_steps > 0) st = setae_discrete_set_max_steps(d, max_steps);
  if (!st) st = setae_discrete_run(d);
  if (st && d) fprintf(stderr, "run: %s\n", setae_discrete_message(d));
  *st_out = st;
  return d;
}

/* 1. P_c = 1e20 on five pillars, no t_stop */
static void check_no_detach(void) {
  const double PC = 1e20, V = 0.1;
  setae_scene *sc = scene_of(200, 0, 0, 4.5, V, SETAE_ADHESION_PC, PC);
  if (!sc) return;
  int st;
  setae_discrete *d = engine(sc, SETAE_DISCRETE_LINALG_DENSE, 1e-10, 20000, &st);
  CHECK(st == SETAE_OK);
  const setae_discrete_summary *Sm = st ? NULL : setae_discrete_get_summary(d);
  if (Sm) {
    five_c f = five_compliance();
    /* relaxed elastic limit (delta_max, f and the lag V g tau are ~1e-20 of the retraction):
     * P_j = -E D z_j, the outer four reach -P_c first, Q = -P_c (4 + z_c/z_o) */
    double Qoff = -PC * (4 + f.z_c / f.z_o);
    double Lc = 1 + PC * f.rowmax / (E * 0.5), t_cap = 10 + 100 * Lc / V;
    printf("P_c = 1e20: Q_off %.12g (limit %.12g), t_end %.6g, t_cap %.12g (expected %.12g), "
           "steps %ld, n %zu\n",
           Sm->Q_pulloff, Qoff, Sm->t_end, Sm->t_cap, t_cap, Sm->steps, Sm->n_pillars);
    CHECK(Sm->n_pillars == 5 && Sm->detached && !Sm->capped);
    CHECK(fabs(Sm->Q_pulloff / Qoff - 1) <= 1e-8);
    CHECK(fabs(Sm->t_cap / t_cap - 1) <= 1e-12);
    CHECK(Sm->t_end < Sm->t_cap && Sm->t_last == Sm->t_end);
    CHECK(Sm->steps <= 2000);
  }
  setae_discrete_free(&d);
  setae_scene_free(&sc);
}

typedef struct {
  setae_discrete *d;
  const setae_discrete_summary *S;
} run_t;

static run_t run_offset(double x0, double y0, setae_discrete_linalg la, size_t nt,
                        const double *tt) {
  run_t r = {NULL, NULL};
  setae_scene *sc = scene_of(120, x0, y0, NAN, 0.1, SETAE_ADHESION_PC, 0.3);
  if (!sc) return r;
  char msg[512];
  int st = setae_discrete_create(sc, &r.d, msg, sizeof msg);
  if (!st) st = setae_discrete_set_linalg(r.d, la);
  if (!st) st = setae_discrete_set_rtol(r.d, 1e-8);
  if (!st) st = setae_discrete_set_output_times(r.d, nt, tt);
  double tp = 10;
  if (!st) st = setae_discrete_set_pillar_times(r.d, 1, &tp);
  if (!st) st = setae_discrete_run(r.d);
  if (st) fprintf(stderr, "offset (%g, %g): %s\n", x0, y0, r.d ? setae_discrete_message(r.d) : msg);
  CHECK(st == SETAE_OK);
  r.S = st ? NULL : setae_discrete_get_summary(r.d);
  setae_scene_free(&sc);
  return r;
}

/* 2. the patch on an offset punch */
static void check_offset(void) {
  double tt[41];
  for (int k = 0; k < 41; k++) tt[k] = 0.75 * k;
  for (int pass = 0; pass < 2; pass++) {
    setae_discrete_linalg la = pass ? SETAE_DISCRETE_LINALG_FFT : SETAE_DISCRETE_LINALG_DENSE;
    run_t c = run_offset(0, 0, la, 41, tt), o = run_offset(12 * S, -5 * S, la, 41, tt);
    if (c.S && o.S) {
      size_t nr = setae_discrete_nrows(c.d);
      const setae_discrete_row *rc = setae_discrete_rows(c.d), *ro = setae_discrete_rows(o.d);
      double qmax = 0, dq = 0, dt = 0;
      int same = nr == setae_discrete_nrows(o.d);
      for (size_t k = 0; same && k < nr; k++) {
        qmax = fmax(qmax, fabs(rc[k].Q));
        dq = fmax(dq, fabs(rc[k].Q - ro[k].Q));
        dt = fmax(dt, fabs(rc[k].t - ro[k].t));
        same &= rc[k].n_attached == ro[k].n_attached && rc[k].is_event == ro[k].is_event;
      }
      printf("%s: centred %zu pillars, offset (48, -20) %zu pillars; rows %zu/%zu; max |dQ|/max|Q| "
             "%.3g, max |dt| %.3g; Q_off %.15g / %.15g; events %zu+%zu / %zu+%zu\n",
             pass ? "fft" : "dense", c.S->n_pillars, o.S->n_pillars, nr,
             setae_discrete_nrows(o.d), dq / qmax, dt, c.S->Q_pulloff, o.S->Q_pulloff,
             c.S->touch_events, c.S->detach_events, o.S->touch_events, o.S->detach_events);
      CHECK(same);
      CHECK(c.S->n_pillars == o.S->n_pillars);
      CHECK(dq <= 1e-12 * qmax && dt <= 1e-12 * 30);
      CHECK(fabs(c.S->Q_pulloff - o.S->Q_pulloff) <= 1e-12 * fabs(c.S->Q_pulloff));
      CHECK(fabs(c.S->t_end - o.S->t_end) <= 1e-12 * c.S->t_end);
      CHECK(c.S->touch_events == o.S->touch_events && c.S->detach_events == o.S->detach_events);
      CHECK(c.S->radius == o.S->radius && o.S->radius_auto);
      /* pillar rows in absolute coordinates: every offset site is a centred one moved by x_p */
      size_t np = setae_discrete_npillar_rows(c.d);
      const setae_pillar_row *pc = setae_discrete_pillar_rows(c.d),
                             *po = setae_discrete_pillar_rows(o.d);
      int abs_ok = np == setae_discrete_npillar_rows(o.d) && np > 0;
      for (size_t k = 0; abs_ok && k < np; k++)
        abs_ok = po[k].x == pc[k].x + 12 * S && po[k].y == pc[k].y - 5 * S &&
                 po[k].state == pc[k].state && fabs(po[k].P - pc[k].P) <= 1e-12 * qmax;
      CHECK(abs_ok);
      if (pass == 0) {
        run_t h = run_offset(50, 0, la, 41, tt);
        if (h.S) {
          printf("offset (50, 0): %zu pillars, Q_off %.10g, steps %ld (centred %ld)\n",
                 h.S->n_pillars, h.S->Q_pulloff, h.S->steps, c.S->steps);
          CHECK(h.S->n_pillars == c.S->n_pillars);
          CHECK(h.S->detached && h.S->steps <= 3 * c.S->steps);
        }
        setae_discrete_free(&h.d);
      }
    }
    setae_discrete_free(&c.d);
    setae_discrete_free(&o.d);
  }
}

/* 3. the cost estimate */
static void check_estimate(void) {
  setae_scene *sc = scene_of(200, 0, 0, 4.5, 0.1, SETAE_ADHESION_PC, 0.3);
  setae_discrete *d = NULL;
  setae_discrete_cost c;
  if (sc && setae_discrete_create(sc, &d, NULL, 0) == SETAE_OK) {
    CHECK(setae_discrete_estimate(d, &c) == SETAE_OK);
    double n = PI * 4.5 * 4.5 / (S * S);
    printf("estimate, five pillars: %.6g pillars, %.6g unknowns, %.3g bytes, %.3g steps\n",
           c.pillars, c.unknowns, c.bytes, c.steps);
    CHECK(fabs(c.pillars - n) <= 1e-12 * n && fabs(c.unknowns - 2 * n) <= 1e-12 * n);
    CHECK(c.bytes > 0 && c.steps > 10 && c.steps < 1e4 && !c.over_work && !c.over_memory);
    CHECK(c.method == SETAE_DISCRETE_REDUCED && c.linalg == SETAE_DISCRETE_LINALG_DENSE); /* AUTO, displacement: the reduced engine, as the run */
    CHECK(setae_discrete_estimate(NULL, &c) == SETAE_ERR_INVALID);
  }
  setae_discrete_free(&d);
  setae_scene_free(&sc);
  /* radius 400 b: pi 1e4 pillars, past the work bound (no run) */
  sc = scene_of(200, 0, 0, 400, 0.1, SETAE_ADHESION_PC, 0.3);
  if (sc && setae_discrete_create(sc, &d, NULL, 0) == SETAE_OK) {
    CHECK(setae_discrete_estimate(d, &c) == SETAE_OK);
    printf("estimate, radius 400: %.6g pillars, %.3g steps, %.3g pillar-steps, over_work %d\n",
           c.pillars, c.steps, c.pillar_steps, c.over_work);
    CHECK(fabs(c.pillars - PI * 1e4) <= 1e-9 * c.pillars);
    CHECK(c.linalg == SETAE_DISCRETE_LINALG_FFT && c.over_work && !c.over_memory);
  }
  setae_discrete_free(&d);
  setae_scene_free(&sc);
  /* radius 4000 b, dense: 3.1e6 pillars and 2 N^2 doubles = 1.6e14 bytes, refused by the run
   * before anything is allocated (create accepts it: its default is the FFT path) */
  sc = scene_of(200, 0, 0, 4000, 0.1, SETAE_ADHESION_PC, 0.3);
  if (sc && setae_discrete_create(sc, &d, NULL, 0) == SETAE_OK) {
    CHECK(setae_discrete_set_linalg(d, SETAE_DISCRETE_LINALG_DENSE) == SETAE_OK);
    CHECK(setae_discrete_estimate(d, &c) == SETAE_OK);
    CHECK(c.bytes > 1e14 && c.over_memory && c.bytes > c.bytes_limit);
    int st = setae_discrete_run(d);
    printf("dense radius 4000: %s: %s\n", setae_strerror(st), setae_discrete_message(d));
    CHECK(st == SETAE_ERR_INVALID && strstr(setae_discrete_message(d), "dense") &&
          strstr(setae_discrete_message(d), "[foundation] radius"));
  } else {
    CHECK(0);
  }
  setae_discrete_free(&d);
  setae_scene_free(&sc);
}

/* 4. slp to delta0 = -1000 on five pillars */
static void check_slp_far(void) {
  const double DL = 1e3, V = 0.1, R = 200;
  setae_scene *sc = scene_of(R, 0, 0, 4.5, V, SETAE_ADHESION_SLP, DL);
  if (!sc) return;
  int st;
  setae_discrete *d = engine(sc, SETAE_DISCRETE_LINALG_DENSE, 1e-8, 0, &st);
  CHECK(st == SETAE_OK);
  const setae_discrete_summary *Sm = st ? NULL : setae_discrete_get_summary(d);
  if (Sm) {
    five_c f = five_compliance();
    const setae_material *m = setae_scene_material(sc);
    double lag = 0;
    for (size_t i = 0; i < setae_material_nterms(m); i++)
      lag += setae_material_g(m)[i] * setae_material_tau(m)[i];
    lag *= V;
    double fo = S * S / (2 * R); /* the outer tips; the centre's is 0 */
    /* the outer four go first, at delta0 = f_o - dl_max; just before, relaxed with the lag:
     * Q = E sum_j z_j (delta0 - lag - f_j) */
    double d0 = fo - DL;
    double Qoff = E * (f.z_c * (d0 - lag) + 4 * f.z_o * (d0 - lag - fo));
    double t_end = 10 + (1 + DL) / V;
    printf("slp dl_max 1e3: t_end %.15g (exact %.15g), Q_off %.12g (relaxed + lag %.12g), "
           "steps %ld\n",
           Sm->t_end, t_end, Sm->Q_pulloff, Qoff, Sm->steps);
    CHECK(Sm->detached && Sm->n_pillars == 5);
    CHECK(fabs(Sm->t_end - t_end) <= 1e-9 * t_end);
    CHECK(fabs(Sm->Q_pulloff / Qoff - 1) <= 1e-6);
    /* 5. the summary keys */
    char buf[16384];
    FILE *tf = tmpfile();
    CHECK(tf != NULL);
    if (tf) {
      setae_print_discrete_summary(tf, sc, d);
      rewind(tf);
      size_t nb = fread(buf, 1, sizeof buf - 1, tf);
      buf[nb] = 0;
      fclose(tf);
      const char *a = strstr(buf, "\nterms_merged = "), *b = strstr(buf, "\nmerge_bound = "),
                 *c = strstr(buf, "\nt_cap = ");
      CHECK(a && b && c && a < b && b < c);
      CHECK(strstr(buf, "\nend = full detachment\n") != NULL);
    }
  }
  setae_discrete_free(&d);
  setae_scene_free(&sc);
}

/* 2b. setae_lattice_create_around: the centre is the nearest site (brute force over a window),
 * and the sites are the origin patch's moved by its index pair */
static void check_around(void) {
  const double cs[][2] = {{12.3, 7.1}, {-50, 0}, {50, 0.01}, {1.99, -1.01}, {-7.7, 33.3}};
  for (int type = 0; type < 2; type++) {
    setae_lattice lt = type ? SETAE_LATTICE_HEXAGONAL : SETAE_LATTICE_SQUARE;
    double dy = type ? 0.5 * sqrt(3.0) * S : S;
    setae_lattice_sites *L0 = NULL;
    CHECK(setae_lattice_create(lt, S, 10, &L0) == SETAE_OK);
    for (size_t c = 0; c < sizeof cs / sizeof cs[0]; c++) {
      double best = INFINITY;
      long bi = 0, bj = 0;
      for (long j = -40; j <= 40; j++)
        for (long i = -60; i <= 60; i++) {
          double x = ((double)i + (type ? 0.5 * (double)j : 0.0)) * S, y = (double)j * dy;
          double d2 = (x - cs[c][0]) * (x - cs[c][0]) + (y - cs[c][1]) * (y - cs[c][1]);
          if (d2 < best) {
            best = d2;
            bi = i;
            bj = j;
          }
        }
      setae_lattice_sites *Lp = NULL;
      CHECK(setae_lattice_create_around(lt, S, 10, cs[c][0], cs[c][1], &Lp) == SETAE_OK);
      if (!Lp) continue;
      long i0, i1, j0, j1;
      setae_lattice_bounds(Lp, &i0, &i1, &j0, &j1);
      CHECK((i0 + i1) == 2 * bi && (j0 + j1) == 2 * bj);
      size_t n = setae_lattice_n(Lp);
      int ok = n == setae_lattice_n(L0);
      for (size_t k = 0; ok && k < n; k++) {
        long i = setae_lattice_i(Lp)[k], j = setae_lattice_j(Lp)[k];
        double x = ((double)i + (type ? 0.5 * (double)j : 0.0)) * S, y = (double)j * dy;
        ok = i - bi == setae_lattice_i(L0)[k] && j - bj == setae_lattice_j(L0)[k] &&
             setae_lattice_x(Lp)[k] == x && setae_lattice_y(Lp)[k] == y;
      }
      CHECK(ok);
      setae_lattice_free(&Lp);
    }
    setae_lattice_free(&L0);
  }
  setae_lattice_sites *Lp = NULL;
  CHECK(setae_lattice_create_around(SETAE_LATTICE_SQUARE, S, 10, 1e7 * S, 0, &Lp) ==
        SETAE_ERR_INVALID && Lp == NULL);
  CHECK(setae_lattice_create_around(SETAE_LATTICE_SQUARE, S, 10, NAN, 0, &Lp) == SETAE_ERR_INVALID);
}

int main(void) {
  check_no_detach();
  check_offset();
  check_around();
  check_estimate();
  check_slp_far();
  CHECK_DONE();
}
