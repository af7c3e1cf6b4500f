/* test_nvec.c: setae's compiled serial vector operations (src/lib/util/nvec.c) against SUNDIALS'
 * own serial vector, bit for bit: every operation it replaces, on random data with zeros, ±1 and
 * signed values, every special case of N_VLinearSum and N_VScale (coefficients 1, -1, equal,
 * opposite, other; outputs aliased to either input or not), lengths 0..9 and 1000; clones carry
 * the operations; a non-serial vector is refused. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>

#include "check.h"
#include "util/nvec.h"

static uint64_t rng = 88172645463325252ull;
static double draw(void) {
  rng ^= rng << 13;
  rng ^= rng >> 7;
  rng ^= rng << 17;
  uint64_t k = rng % 16;
  if (k == 0) return 0.0;
  if (k == 1) return 1.0;
  if (k == 2) return -1.0;
  return ((double)(rng >> 11) / 9007199254740992.0 - 0.5) * 1e3 / (double)(k * k);
}

static int same_bits(const double *a, const double *b, size_t n) {
  return n == 0 || memcmp(a, b, n * sizeof *a) == 0;
}
static int same_real(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

/* the pair: s* SUNDIALS' vectors, f* setae's, with the same data */
static N_Vector_ID custom_id(N_Vector v) {
  (void)v;
  return SUNDIALS_NVEC_CUSTOM;
}

typedef struct {
  N_Vector s[4], f[4];
  size_t n;
} pair;

static void fill(pair *p) {
  for (int k = 0; k < 4; k++) {
    double *sd = N_VGetArrayPointer(p->s[k]), *fd = N_VGetArrayPointer(p->f[k]);
    for (size_t i = 0; i < p->n; i++) sd[i] = fd[i] = draw();
  }
}
static int same(const pair *p, int k) {
  return same_bits(N_VGetArrayPointer(p->s[k]), N_VGetArrayPointer(p->f[k]), p->n);
}

int main(void) {
  SUNContext ctx = NULL;
  if (SUNContext_Create(NULL, &ctx) != 0) return 2;
  const size_t ns[] = {0, 1, 2, 3, 5, 9, 1000};
  const double cs[] = {1.0, -1.0, 0.0, 2.5, -2.5, 0.3};
  long compared = 0;
  for (size_t in = 0; in < sizeof ns / sizeof ns[0]; in++) {
    pair p = {.n = ns[in]};
    for (int k = 0; k < 4; k++) {
      p.s[k] = N_VNew_Serial((sunindextype)p.n, ctx);
      p.f[k] = setae_nvec_new((sunindextype)p.n, ctx);
      CHECK(p.s[k] && p.f[k]);
    }
    /* N_VLinearSum: every (a, b) pair, z distinct, z == x, z == y */
    for (size_t ia = 0; ia < 6; ia++)
      for (size_t ib = 0; ib < 6; ib++)
        for (int alias = 0; alias < 3; alias++) {
          double a = cs[ia], b = cs[ib];
          if (ia == 5 && ib == 3) b = 0.3; /* a == b */
          if (ia == 3 && ib == 4) b = -2.5; /* a == -b */
          fill(&p);
          int z = alias == 0 ? 2 : alias == 1 ? 0 : 1;
          N_VLinearSum(a, p.s[0], b, p.s[1], p.s[z]);
          N_VLinearSum(a, p.f[0], b, p.f[1], p.f[z]);
          CHECK(same(&p, z));
          compared++;
        }
    for (size_t ic = 0; ic < 6; ic++)
      for (int alias = 0; alias < 2; alias++) {
        fill(&p);
        int z = alias ? 0 : 2;
        N_VScale(cs[ic], p.s[0], p.s[z]);
        N_VScale(cs[ic], p.f[0], p.f[z]);
        CHECK(same(&p, z));
        fill(&p);
        N_VConst(cs[ic], p.s[z]);
        N_VConst(cs[ic], p.f[z]);
        CHECK(same(&p, z));
        fill(&p);
        N_VAddConst(p.s[0], cs[ic], p.s[z]);
        N_VAddConst(p.f[0], cs[ic], p.f[z]);
        CHECK(same(&p, z));
        fill(&p);
        N_VCompare(fabs(cs[ic]), p.s[0], p.s[z]);
        N_VCompare(fabs(cs[ic]), p.f[0], p.f[z]);
        CHECK(same(&p, z));
        compared += 4;
      }
    for (int alias = 0; alias < 2; alias++) {
      int z = alias ? 0 : 2;
      fill(&p);
      N_VProd(p.s[0], p.s[1], p.s[z]);
      N_VProd(p.f[0], p.f[1], p.f[z]);
      CHECK(same(&p, z));
      fill(&p);
      N_VDiv(p.s[0], p.s[1], p.s[z]); /* zeros in y: inf and NaN, compared as bits too */
      N_VDiv(p.f[0], p.f[1], p.f[z]);
      CHECK(same(&p, z));
      fill(&p);
      N_VAbs(p.s[0], p.s[z]);
      N_VAbs(p.f[0], p.f[z]);
      CHECK(same(&p, z));
      fill(&p);
      N_VInv(p.s[0], p.s[z]);
      N_VInv(p.f[0], p.f[z]);
      CHECK(same(&p, z));
      compared += 4;
    }
    /* reductions (N_VMin reads element 0: not on an empty vector) */
    fill(&p);
    CHECK(same_real(N_VDotProd(p.s[0], p.s[1]), N_VDotProd(p.f[0], p.f[1])));
    CHECK(same_real(N_VMaxNorm(p.s[0]), N_VMaxNorm(p.f[0])));
    CHECK(same_real(N_VWL2Norm(p.s[0], p.s[1]), N_VWL2Norm(p.f[0], p.f[1])));
    CHECK(same_real(N_VL1Norm(p.s[0]), N_VL1Norm(p.f[0])));
    CHECK(same_real(N_VWSqrSumLocal(p.s[0], p.s[1]), N_VWSqrSumLocal(p.f[0], p.f[1])));
    CHECK(same_real(N_VWSqrSumMaskLocal(p.s[0], p.s[1], p.s[2]),
                    N_VWSqrSumMaskLocal(p.f[0], p.f[1], p.f[2])));
    CHECK(same_real(N_VDotProdLocal(p.s[0], p.s[1]), N_VDotProdLocal(p.f[0], p.f[1])));
    CHECK(same_real(N_VL1NormLocal(p.s[0]), N_VL1NormLocal(p.f[0])));
    CHECK(same_real(N_VMaxNormLocal(p.s[0]), N_VMaxNormLocal(p.f[0])));
    if (p.n > 0) {
      CHECK(same_real(N_VWrmsNorm(p.s[0], p.s[1]), N_VWrmsNorm(p.f[0], p.f[1])));
      CHECK(same_real(N_VWrmsNormMask(p.s[0], p.s[1], p.s[2]),
                      N_VWrmsNormMask(p.f[0], p.f[1], p.f[2])));
      CHECK(same_real(N_VMin(p.s[0]), N_VMin(p.f[0])));
      CHECK(same_real(N_VMinLocal(p.s[0]), N_VMinLocal(p.f[0])));
    }
    compared += 13;
    /* the generic fused fallbacks run through the replaced operations */
    {
      fill(&p);
      double c[3] = {0.7, -1.0, 1.0};
      N_Vector Xs[3] = {p.s[0], p.s[1], p.s[2]}, Xf[3] = {p.f[0], p.f[1], p.f[2]};
      CHECK(N_VLinearCombination(3, c, Xs, p.s[3]) == 0);
      CHECK(N_VLinearCombination(3, c, Xf, p.f[3]) == 0);
      CHECK(same(&p, 3));
      compared++;
    }
    /* a clone has the same operations */
    N_Vector c = N_VClone(p.f[0]);
    CHECK(c && c->ops->nvdotprod == p.f[0]->ops->nvdotprod &&
          c->ops->nvdotprod != p.s[0]->ops->nvdotprod);
    if (c) N_VDestroy(c);
    for (int k = 0; k < 4; k++) {
      N_VDestroy(p.s[k]);
      N_VDestroy(p.f[k]);
    }
  }
  /* a vector that is not serial is refused */
  N_Vector mv = N_VNewEmpty(ctx);
  CHECK(mv && setae_nvec_fast_ops(mv) == -1); /* no operations at all */
  if (mv) {
    mv->ops->nvgetvectorid = custom_id;
    CHECK(setae_nvec_fast_ops(mv) == -1); /* another kind of vector */
    CHECK(mv->ops->nvdotprod == NULL);
    N_VFreeEmpty(mv);
  }
  CHECK(setae_nvec_fast_ops(NULL) == -1);
  printf("%ld comparisons\n", compared);
  SUNContext_Free(&ctx);
  CHECK_DONE();
}
