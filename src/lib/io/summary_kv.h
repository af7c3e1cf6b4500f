/* summary_kv.h: the key = value lines of the summaries (private; io/summary_kv.c), shared by
 * the homogenized (output.c) and the discrete (output_discrete.c) summaries. */
#ifndef SETAE_IO_SUMMARY_KV_H
#define SETAE_IO_SUMMARY_KV_H

#include <stdio.h>

#include "setae/material.h"

#include "setae/io.h"

/* One key to the visitor: a number, an integer, a text. */
void setae_kv(const setae_summary_visitor *f, const char *key, double v);
void setae_kl(const setae_summary_visitor *f, const char *key, long v);
void setae_ks(const setae_summary_visitor *f, const char *key, const char *v);
/* The visitor that prints "key = v" lines to f (%.10g, "nan"); ctx is the FILE. */
setae_summary_visitor setae_kv_file(FILE *f);
/* tau_R for the dimensionless groups: the g-weighted mean relaxation time sum g tau / sum g
 * (equal to tau for the standard solid; NaN for an elastic material). */
double setae_tau_R_of(const setae_material *m);

/* issue 21: unit_length, unit_force, unit_time and unit_stress (force/length^2) of a scene whose
 * units are named ([units]); nothing for consistent, unnamed units. */
struct setae_scene;
void setae_kv_units(const setae_summary_visitor *f, const struct setae_scene *sc);

#endif
