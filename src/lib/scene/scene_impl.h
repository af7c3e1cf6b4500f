/* scene_impl.h: private layout of setae_scene (shared by scene.c, solver.c and io). */
#ifndef SETAE_SCENE_IMPL_H
#define SETAE_SCENE_IMPL_H

#include "setae/scene.h"

struct setae_scene {
  setae_material *material;
  setae_protocol *protocol;
  setae_foundation_type foundation;
  double k_inf; /* relaxed foundation stiffness [pressure/length] */
  setae_fibrillar_derived fib; /* fibrillar; for discrete the same derived values (A_e, k_inf) */
  setae_discrete_array disc;   /* discrete only: as set, backing H and nu NaN unless a layer */
  int has_punch;
  setae_punch punch; /* unused fields NaN */
  double R;     /* punch radius [length]: punch.R (sphere, power), NaN otherwise */
  setae_adhesion_law adhesion;
  double dl_max; /* SLP critical elongation [length] */
  double p_c;    /* critical pressure of the pc and schapery laws [pressure] (NaN: a force form) */
  double Gc, b_adh, chi; /* Schapery in the Gc form (NaN otherwise) */
  double P_c;    /* pc / schapery given by the pillar force [force] (NaN otherwise) */
  double G_k;    /* schapery by Kendall's G_c [energy/area], P_c from the array (NaN otherwise) */
  size_t n_out;
  double t_stop;
  double rtol;
  double tilt_x, tilt_y; /* the punch face's slopes (0: aligned) */
  long rect_nx, rect_ny; /* discrete: a rectangular patch of nx x ny pillars (0: the disc) */
  /* issue 20: discrete, explicit sites (sites_n = 0: none); c0 and strength NULL when not given */
  size_t sites_n;
  double *sites_x, *sites_y, *sites_c0, *sites_str;
  setae_strength_law strength; /* issue 20: the pillars' strength law (UNIFORM: equal) */
  double strength_shape;        /* its m or cv (NaN for UNIFORM) */
  unsigned long strength_seed;
  char unit_length[16], unit_force[16], unit_time[16]; /* issue 21: "" unless named */
  /* issue 21: the pillar geometry as given, for the fibrillar foundation by its geometry (and the
   * discrete one): the validity notes and the keys foundation.b, l, spacing, E_inf (fib_geom_set
   * 0: none, as for c0bar or Winkler) */
  setae_fibril_array fib_geom;
  int fib_geom_set;
};

/* The part of a scene that setae_scene_check_fault blames, so that a reader can point at the key
 * (and, for a table, the point) that holds it. */
typedef enum {
  SETAE_SCENE_FAULT_NONE = 0,
  SETAE_SCENE_FAULT_MATERIAL,   /* not set */
  SETAE_SCENE_FAULT_FOUNDATION, /* not set */
  SETAE_SCENE_FAULT_PUNCH,      /* not set */
  SETAE_SCENE_FAULT_PROTOCOL,   /* not set, or the protocol as a whole */
  SETAE_SCENE_FAULT_KNOT,       /* the protocol knot *knot (for a table: its point) */
  SETAE_SCENE_FAULT_LAW,        /* the adhesion law, in combination with the protocol */
  SETAE_SCENE_FAULT_T_STOP,     /* t_stop (missing where the protocol has no end) */
  SETAE_SCENE_FAULT_PUNCH_SHAPE, /* the punch's shape or offset, for the foundation */
  SETAE_SCENE_FAULT_LAW_CONSTANT, /* the law's constant (p_c, P_c, Gc), for the foundation */
  SETAE_SCENE_FAULT_STRENGTH     /* the strength law, for the foundation or the adhesion law */
} setae_scene_fault;

/* setae_scene_check, also telling which part is at fault (*fault) and, for
 * SETAE_SCENE_FAULT_KNOT, the index of the knot (*knot). fault and knot may be NULL. */
int setae_scene_check_fault(const setae_scene *s, setae_scene_fault *fault, size_t *knot,
                            char *msg, size_t msglen);

/* Deep copy; NULL on allocation failure. */
setae_scene *setae_scene_clone(const setae_scene *s);

#endif
