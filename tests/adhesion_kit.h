/* adhesion_kit.h: the adhesion law of a test scene by its enum (test-only), the switch the
 * discrete tests used to write out each. */
#ifndef SETAE_TEST_ADHESION_KIT_H
#define SETAE_TEST_ADHESION_KIT_H

#include "setae/scene.h"

/* law none, slp (crit = dl_max), pc or schapery (crit = the critical pillar force P_c) */
static inline int tk_set_adhesion(setae_scene *sc, setae_adhesion_law law, double crit) {
  switch (law) {
  case SETAE_ADHESION_NONE: return setae_scene_set_adhesion_none(sc);
  case SETAE_ADHESION_SLP: return setae_scene_set_adhesion_slp(sc, crit);
  case SETAE_ADHESION_PC: return setae_scene_set_adhesion_pc_force(sc, crit);
  case SETAE_ADHESION_SCHAPERY: return setae_scene_set_adhesion_schapery_force(sc, crit);
  }
  return SETAE_ERR_INVALID;
}

#endif
