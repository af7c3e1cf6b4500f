/* summary_kv.h: the key = value lines of the summaries (private; io/summary_kv.c), shared by
 * the homogenized (output.c) and the discrete (output_discrete.c) summaries. */
#ifndef SETAE_IO_SUMMARY_KV_H
#define SETAE_IO_SUMMARY_KV_H

#include <stdio.h>

#include "setae/material.h"

/* "key = v" with %.10g, or "key = nan". */
void setae_kv(FILE *f, const char *key, double v);
/* "key = v" for an integer. */
void setae_kl(FILE *f, const char *key, long v);
/* tau_R for the dimensionless groups: the g-weighted mean relaxation time sum g tau / sum g
 * (equal to tau for the standard solid; NaN for an elastic material). */
double setae_tau_R_of(const setae_material *m);

#endif
