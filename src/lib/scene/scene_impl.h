/* scene_impl.h: private layout of setae_scene (shared by scene.c, solver.c and io). */
#ifndef SETAE_SCENE_IMPL_H
#define SETAE_SCENE_IMPL_H

#include "setae/scene.h"

struct setae_scene {
  setae_material *material;
  setae_protocol *protocol;
  setae_foundation_type foundation;
  double k_inf; /* relaxed foundation stiffness [pressure/length] */
  setae_fibrillar_derived fib;
  double R;     /* punch radius [length] */
  setae_adhesion_law adhesion;
  double dl_max; /* SLP critical elongation [length] */
  double p_c;    /* critical pressure of the pc and schapery laws [pressure] */
  double Gc, b_adh, chi; /* Schapery in the Gc form (NaN otherwise) */
  size_t n_out;
  double t_stop;
  double rtol;
};

/* Deep copy; NULL on allocation failure. */
setae_scene *setae_scene_clone(const setae_scene *s);

#endif
