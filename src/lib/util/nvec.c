/* nvec.c: SUNDIALS' serial vector operations compiled with setae (see nvec.h). Each function
 * below is the operation of nvector_serial.c (SUNDIALS 6.4.1) with the same special cases and
 * the same order of floating-point operations, so that results are bit-identical. */
#include "util/nvec.h"

#include <math.h>

#define NV_N(v) ((size_t)NV_LENGTH_S(v))
#define NV_D(v) (NV_DATA_S(v))

static void fv_axpy(realtype a, N_Vector x, N_Vector y) {
  size_t n = NV_N(x);
  const realtype *xd = NV_D(x);
  realtype *yd = NV_D(y);
  if (a == 1.0) {
    for (size_t i = 0; i < n; i++) yd[i] += xd[i];
    return;
  }
  if (a == -1.0) {
    for (size_t i = 0; i < n; i++) yd[i] -= xd[i];
    return;
  }
  for (size_t i = 0; i < n; i++) yd[i] += a * xd[i];
}

static void fv_linearsum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z) {
  size_t n = NV_N(x);
  if (b == 1.0 && z == y) {
    fv_axpy(a, x, y);
    return;
  }
  if (a == 1.0 && z == x) {
    fv_axpy(b, y, x);
    return;
  }
  const realtype *xd = NV_D(x), *yd = NV_D(y);
  realtype *zd = NV_D(z);
  if (a == 1.0 && b == 1.0) {
    for (size_t i = 0; i < n; i++) zd[i] = xd[i] + yd[i];
    return;
  }
  if ((a == 1.0 && b == -1.0) || (a == -1.0 && b == 1.0)) {
    /* x - y for (1, -1), y - x for (-1, 1) */
    const realtype *p = a == 1.0 ? xd : yd, *q = a == 1.0 ? yd : xd;
    for (size_t i = 0; i < n; i++) zd[i] = p[i] - q[i];
    return;
  }
  if (a == 1.0 || b == 1.0) {
    /* c v1 + v2 with (c, v1, v2) = (b, y, x) or (a, x, y) */
    int t = a == 1.0;
    realtype c = t ? b : a;
    const realtype *v1 = t ? yd : xd, *v2 = t ? xd : yd;
    for (size_t i = 0; i < n; i++) zd[i] = (c * v1[i]) + v2[i];
    return;
  }
  if (a == -1.0 || b == -1.0) {
    /* c v1 - v2 */
    int t = a == -1.0;
    realtype c = t ? b : a;
    const realtype *v1 = t ? yd : xd, *v2 = t ? xd : yd;
    for (size_t i = 0; i < n; i++) zd[i] = (c * v1[i]) - v2[i];
    return;
  }
  if (a == b) {
    for (size_t i = 0; i < n; i++) zd[i] = a * (xd[i] + yd[i]);
    return;
  }
  if (a == -b) {
    for (size_t i = 0; i < n; i++) zd[i] = a * (xd[i] - yd[i]);
    return;
  }
  for (size_t i = 0; i < n; i++) zd[i] = (a * xd[i]) + (b * yd[i]);
}

static void fv_const(realtype c, N_Vector z) {
  size_t n = NV_N(z);
  realtype *zd = NV_D(z);
  for (size_t i = 0; i < n; i++) zd[i] = c;
}

static void fv_prod(N_Vector x, N_Vector y, N_Vector z) {
  size_t n = NV_N(x);
  const realtype *xd = NV_D(x), *yd = NV_D(y);
  realtype *zd = NV_D(z);
  for (size_t i = 0; i < n; i++) zd[i] = xd[i] * yd[i];
}

static void fv_div(N_Vector x, N_Vector y, N_Vector z) {
  size_t n = NV_N(x);
  const realtype *xd = NV_D(x), *yd = NV_D(y);
  realtype *zd = NV_D(z);
  for (size_t i = 0; i < n; i++) zd[i] = xd[i] / yd[i];
}

static void fv_scale(realtype c, N_Vector x, N_Vector z) {
  size_t n = NV_N(x);
  realtype *zd = NV_D(z);
  if (z == x) {
    for (size_t i = 0; i < n; i++) zd[i] *= c;
    return;
  }
  const realtype *xd = NV_D(x);
  if (c == 1.0)
    for (size_t i = 0; i < n; i++) zd[i] = xd[i];
  else if (c == -1.0)
    for (size_t i = 0; i < n; i++) zd[i] = -xd[i];
  else
    for (size_t i = 0; i < n; i++) zd[i] = c * xd[i];
}

static void fv_abs(N_Vector x, N_Vector z) {
  size_t n = NV_N(x);
  const realtype *xd = NV_D(x);
  realtype *zd = NV_D(z);
  for (size_t i = 0; i < n; i++) zd[i] = fabs(xd[i]);
}

static void fv_inv(N_Vector x, N_Vector z) {
  size_t n = NV_N(x);
  const realtype *xd = NV_D(x);
  realtype *zd = NV_D(z);
  for (size_t i = 0; i < n; i++) zd[i] = 1.0 / xd[i];
}

static void fv_addconst(N_Vector x, realtype b, N_Vector z) {
  size_t n = NV_N(x);
  const realtype *xd = NV_D(x);
  realtype *zd = NV_D(z);
  for (size_t i = 0; i < n; i++) zd[i] = xd[i] + b;
}

static realtype fv_dotprod(N_Vector x, N_Vector y) {
  size_t n = NV_N(x);
  const realtype *xd = NV_D(x), *yd = NV_D(y);
  realtype s = 0;
  for (size_t i = 0; i < n; i++) s += xd[i] * yd[i];
  return s;
}

static realtype fv_maxnorm(N_Vector x) {
  size_t n = NV_N(x);
  const realtype *xd = NV_D(x);
  realtype m = 0;
  for (size_t i = 0; i < n; i++)
    if (fabs(xd[i]) > m) m = fabs(xd[i]);
  return m;
}

static realtype fv_wsqrsum(N_Vector x, N_Vector w) {
  size_t n = NV_N(x);
  const realtype *xd = NV_D(x), *wd = NV_D(w);
  realtype s = 0;
  for (size_t i = 0; i < n; i++) {
    realtype p = xd[i] * wd[i];
    s += p * p;
  }
  return s;
}

static realtype fv_wsqrsummask(N_Vector x, N_Vector w, N_Vector id) {
  size_t n = NV_N(x);
  const realtype *xd = NV_D(x), *wd = NV_D(w), *idd = NV_D(id);
  realtype s = 0;
  for (size_t i = 0; i < n; i++)
    if (idd[i] > 0) {
      realtype p = xd[i] * wd[i];
      s += p * p;
    }
  return s;
}

static realtype fv_wrmsnorm(N_Vector x, N_Vector w) {
  return sqrt(fv_wsqrsum(x, w) / (realtype)NV_LENGTH_S(x));
}

static realtype fv_wrmsnormmask(N_Vector x, N_Vector w, N_Vector id) {
  return sqrt(fv_wsqrsummask(x, w, id) / (realtype)NV_LENGTH_S(x));
}

static realtype fv_min(N_Vector x) {
  size_t n = NV_N(x);
  const realtype *xd = NV_D(x);
  realtype m = xd[0];
  for (size_t i = 1; i < n; i++)
    if (xd[i] < m) m = xd[i];
  return m;
}

static realtype fv_wl2norm(N_Vector x, N_Vector w) { return sqrt(fv_wsqrsum(x, w)); }

static realtype fv_l1norm(N_Vector x) {
  size_t n = NV_N(x);
  const realtype *xd = NV_D(x);
  realtype s = 0;
  for (size_t i = 0; i < n; i++) s += fabs(xd[i]);
  return s;
}

static void fv_compare(realtype c, N_Vector x, N_Vector z) {
  size_t n = NV_N(x);
  const realtype *xd = NV_D(x);
  realtype *zd = NV_D(z);
  for (size_t i = 0; i < n; i++) zd[i] = fabs(xd[i]) >= c ? 1.0 : 0.0;
}

int setae_nvec_fast_ops(N_Vector v) {
  if (!v || !v->ops || !v->ops->nvgetvectorid || N_VGetVectorID(v) != SUNDIALS_NVEC_SERIAL)
    return -1;
  N_Vector_Ops o = v->ops;
  o->nvlinearsum = fv_linearsum;
  o->nvconst = fv_const;
  o->nvprod = fv_prod;
  o->nvdiv = fv_div;
  o->nvscale = fv_scale;
  o->nvabs = fv_abs;
  o->nvinv = fv_inv;
  o->nvaddconst = fv_addconst;
  o->nvdotprod = fv_dotprod;
  o->nvmaxnorm = fv_maxnorm;
  o->nvwrmsnorm = fv_wrmsnorm;
  o->nvwrmsnormmask = fv_wrmsnormmask;
  o->nvmin = fv_min;
  o->nvwl2norm = fv_wl2norm;
  o->nvl1norm = fv_l1norm;
  o->nvcompare = fv_compare;
  o->nvdotprodlocal = fv_dotprod;
  o->nvmaxnormlocal = fv_maxnorm;
  o->nvminlocal = fv_min;
  o->nvl1normlocal = fv_l1norm;
  o->nvwsqrsumlocal = fv_wsqrsum;
  o->nvwsqrsummasklocal = fv_wsqrsummask;
  return 0;
}

N_Vector setae_nvec_new(sunindextype n, SUNContext ctx) {
  N_Vector v = N_VNew_Serial(n, ctx);
  if (v && setae_nvec_fast_ops(v) != 0) {
    N_VDestroy(v);
    return NULL;
  }
  return v;
}
