/* scale.h: the scale-range test of dimensional inputs (private; the range is SETAE_SCALE_MIN,
 * SETAE_SCALE_MAX of setae/scene.h). */
#ifndef SETAE_SCALE_H
#define SETAE_SCALE_H

#include <math.h>

#include "setae/scene.h"

/* v in [SETAE_SCALE_MIN, SETAE_SCALE_MAX] (false for NaN) */
static inline int setae_in_scale(double v) { return v >= SETAE_SCALE_MIN && v <= SETAE_SCALE_MAX; }
/* v = 0, or |v| in the range */
static inline int setae_in_scale0(double v) { return v == 0 || setae_in_scale(fabs(v)); }

#endif
