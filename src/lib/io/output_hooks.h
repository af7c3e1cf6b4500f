/* output_hooks.h: private test hook, so tests can make a commit fail half way on purpose. */
#ifndef SETAE_OUTPUT_HOOKS_H
#define SETAE_OUTPUT_HOOKS_H

#include <stddef.h>

#include "setae/io.h"

/* The next commit of o fails at the rename of its k-th target (0-based), as a rename refused by
 * the file system would. For tests only. */
void setae_output_fail_rename(setae_output *o, size_t k);

/* The k-th target (0-based, in the order added or reserved) of o is written to /dev/full, as on
 * a full disk: every write to it fails with ENOSPC. For tests only. */
void setae_output_fail_space(setae_output *o, size_t k);

#endif
