/* nvec.h: private. SUNDIALS' serial N_Vector with its arithmetic compiled as part of setae.
 *
 * Debian's libsundials 6.4.1 is built without optimisation: its N_VDotProd_Serial keeps the sum
 * on the stack and takes about 4.7 ns an element here (validation/README, "Vector operations"),
 * which made the dot products of SUNDIALS' PCG 21 % of the reduced engine's time at N = 1e4.
 * setae_nvec_new() makes the vector with N_VNew_Serial and puts in its ops table this file's
 * versions of the element-wise operations and reductions: the same loops in the same order with
 * the same special cases as nvector_serial.c of SUNDIALS 6.4.1, so every result is bit for bit
 * the one SUNDIALS' own serial vector gives (tests/test_nvec.c checks each operation against
 * it). The vector's content, clone, destroy and array access stay SUNDIALS' own; clones (IDA's and
 * PCG's work vectors) copy the ops table and so get the same operations. Fused operations stay
 * disabled, as in N_VNew_Serial (SUNDIALS' generic fallbacks then call these operations). */
#ifndef SETAE_NVEC_H
#define SETAE_NVEC_H

#include <nvector/nvector_serial.h>

/* N_VNew_Serial(n, ctx) with the operations above; NULL when out of memory. */
N_Vector setae_nvec_new(sunindextype n, SUNContext ctx);

/* Puts the operations above into the ops table of the serial vector v (made by N_VNew_Serial or
 * N_VMake_Serial). Returns 0, or -1 when v is not a serial vector. */
int setae_nvec_fast_ops(N_Vector v);

#endif
