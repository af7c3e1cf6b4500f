/* check.h: minimal assertion helpers shared by the setae test programs. */
#ifndef SETAE_TEST_CHECK_H
#define SETAE_TEST_CHECK_H
#include <math.h>
#include <stdio.h>

static int check_failures = 0;

#define CHECK(cond)                                                            \
  do {                                                                         \
    if (!(cond)) {                                                             \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
      check_failures++;                                                        \
    }                                                                          \
  } while (0)

/* |got - want| <= tol * max(1, |want|) when relative, else <= tol. */
#define CHECK_CLOSE(got, want, tol)                                            \
  do {                                                                         \
    double g_ = (got), w_ = (want), t_ = (tol);                                \
    double e_ = fabs(g_ - w_) / (fabs(w_) > 0 ? fabs(w_) : 1.0);               \
    if (!(e_ <= t_)) {                                                         \
      fprintf(stderr, "%s:%d: CHECK_CLOSE failed: %s = %.17g, want %.17g "     \
                      "(rel err %.3g > %.3g)\n",                               \
              __FILE__, __LINE__, #got, g_, w_, e_, t_);                       \
      check_failures++;                                                        \
    }                                                                          \
  } while (0)

#define CHECK_DONE()                                                           \
  do {                                                                         \
    if (check_failures) {                                                      \
      fprintf(stderr, "%d check(s) failed\n", check_failures);                 \
      return 1;                                                                \
    }                                                                          \
    printf("all checks passed\n");                                             \
    return 0;                                                                  \
  } while (0)
#endif
