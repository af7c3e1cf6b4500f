/* scene_load.h: private entry point of the scene loader: a scene from bytes in memory (used by the
 * fuzz target and the tests; setae_scene_load reads a file through the same code). */
#ifndef SETAE_SCENE_LOAD_H
#define SETAE_SCENE_LOAD_H

#include <stddef.h>

#include "setae/scene.h"

/* setae_scene_load on the len bytes at data (which need not be NUL-terminated and may hold NUL
 * bytes, which are rejected like any control byte), reported under the file name `name`. Same
 * statuses and one-line messages as setae_scene_load; *out is the caller's. */
int setae_scene_load_mem(const char *name, const void *data, size_t len, setae_scene **out,
                         char *err, size_t errlen);

#endif
