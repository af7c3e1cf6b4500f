/* discrete_common.h: the scene and the timed run shared by the discrete-engine benchmark
 * programs (discrete_bench.c, discrete_wp.c, discrete_figs.c); programs, not tests. */
#ifndef SETAE_DISCRETE_COMMON_H
#define SETAE_DISCRETE_COMMON_H

#include <stddef.h>

#include "setae/discrete.h"
#include "setae/scene.h"

/* The issue-10 speed scene: standard solid (rho = 0.5, tau = 1), E_inf = 1, nu = 0.5, b = 1,
 * l = 4, spacing 4, square lattice; a sphere; step-hold-retract (delta_max = 1, t_hold = 10,
 * V = 0.1) under displacement control. */
#define DB_RHO 0.5
#define DB_TAU 1.0
#define DB_E 1.0
#define DB_NU 0.5
#define DB_B 1.0
#define DB_L 4.0
#define DB_S 4.0
#define DB_DMAX 1.0
#define DB_THOLD 10.0
#define DB_V 0.1

/* The patch radius whose square lattice holds about n pillars: n = pi r^2 / s^2. */
double db_radius_for_n(double n);
/* The sphere radius that puts the rigid contact edge at 0.8 of the patch radius at delta_max:
 * R = (0.8 radius)^2 / (2 delta_max). */
double db_sphere_for_radius(double radius);

/* A new scene (caller frees with setae_scene_free), NULL on failure (message on stderr).
 * law: SETAE_ADHESION_NONE, _SLP (crit = dl_max), _PC or _SCHAPERY (crit = P_c);
 * H the layer thickness (backing layer only, NaN otherwise). */
setae_scene *db_make_scene(setae_backing bk, double H, double radius, double R,
                           setae_adhesion_law law, double crit);

/* One run's settings. */
typedef struct {
  setae_discrete_method method;
  setae_discrete_linalg linalg;
  double rtol;            /* IDA */
  double steps_per_scale; /* recurrence */
  size_t n_out;           /* explicit output times (0: t = 0 only) */
  const double *t_out;
  size_t n_pil; /* pillar snapshot times */
  const double *t_pil;
} db_opts;

/* Runs the scene once; *wall the wall time [s] of setae_discrete_run. Returns the status; on
 * failure msg holds the engine's message and *out is NULL; on success *out is the engine (caller
 * frees with setae_discrete_free). */
int db_run(const setae_scene *sc, const db_opts *o, setae_discrete **out, double *wall,
           char *msg, size_t msglen);

/* Wall clock [s]. */
double db_now(void);

const char *db_method_name(setae_discrete_method m);
const char *db_linalg_name(setae_discrete_linalg l);
const char *db_backing_name(setae_backing b);
const char *db_law_name(setae_adhesion_law l);

#endif
