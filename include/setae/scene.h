/* setae/scene.h: a scene = material + foundation + punch + protocol + adhesion law + output.
 *
 * Foundation (eq. 1): p(x,t) = k_inf * integral_0^t Psi(t - tau) dw(x,tau)/dtau dtau, a viscoelastic
 * Winkler foundation with relaxed stiffness k_inf [pressure/length]. The homogenized fibrillar
 * surface of Section 4 is the same foundation with k_inf = E_inf* / c0bar (eq. 23).
 * Punch (eq. 2, 24): paraboloid of radius R, w(r,t) = delta0(t) - r^2/(2R) H(t).
 * Adhesion laws used on unloading (loading is always non-adhesive, p(a,t) = 0 / w(a,t) = 0):
 *   none : non-adhesive unloading, p(a,t) = 0 at the receding edge;
 *   slp  : Shrimali-Lopez-Pamies maximum elongation, delta0(t) - a^2/(2R) = -dl_max (eq. 5).
 * A scene owns deep copies of everything set into it. */
#ifndef SETAE_SCENE_H
#define SETAE_SCENE_H

#include <stddef.h>

#include "setae/material.h"
#include "setae/protocol.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { SETAE_ADHESION_NONE = 0, SETAE_ADHESION_SLP = 1 } setae_adhesion_law;

typedef enum { SETAE_FOUNDATION_WINKLER = 0 } setae_foundation_type;

typedef struct setae_scene setae_scene;

int setae_scene_create(setae_scene **out);
void setae_scene_free(setae_scene **s);

/* Each setter validates its arguments (SETAE_ERR_INVALID) and copies what it is given. */
int setae_scene_set_material(setae_scene *s, const setae_material *m);
int setae_scene_set_winkler(setae_scene *s, double k_inf);            /* k_inf > 0 */
int setae_scene_set_sphere(setae_scene *s, double R);                 /* R > 0 */
int setae_scene_set_protocol(setae_scene *s, const setae_protocol *p);
int setae_scene_set_adhesion_none(setae_scene *s);
int setae_scene_set_adhesion_slp(setae_scene *s, double dl_max);      /* dl_max >= 0 [length] */
/* n >= 2 equally spaced output times on [0, t_last]; t_stop > 0 caps the run (NaN: no cap). */
int setae_scene_set_output(setae_scene *s, size_t n, double t_stop);
/* Relative tolerance of the time integrator, 1e-14 <= rtol <= 1e-2 (default 1e-8). */
int setae_scene_set_rtol(setae_scene *s, double rtol);

/* Getters (NULL / NaN when not set). */
const setae_material *setae_scene_material(const setae_scene *s);
const setae_protocol *setae_scene_protocol(const setae_scene *s);
setae_foundation_type setae_scene_foundation(const setae_scene *s);
double setae_scene_k_inf(const setae_scene *s);
double setae_scene_R(const setae_scene *s);
setae_adhesion_law setae_scene_adhesion(const setae_scene *s);
double setae_scene_dl_max(const setae_scene *s);
size_t setae_scene_output_n(const setae_scene *s);
double setae_scene_t_stop(const setae_scene *s);
double setae_scene_rtol(const setae_scene *s);

/* SETAE_OK when every required part is set and the parts can be combined; otherwise a status and
 * a one-line reason in msg (msg may be NULL). */
int setae_scene_check(const setae_scene *s, char *msg, size_t msglen);

#ifdef __cplusplus
}
#endif
#endif
