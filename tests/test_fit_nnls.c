/* test_fit_nnls.c: Lawson-Hanson NNLS (setae_fit_nnls) on hand-solvable problems: an interior
 * solution (the unconstrained least-squares one), one with an active constraint, a zero right
 * side, and bad arguments. */
#include <math.h>

#include "check.h"
#include "setae/error.h"
#include "setae/fit.h"

/* The unconstrained solution is feasible: A = [1 0; 0 1; 1 1], b = (1, 2, 3) has the exact
 * solution x = (1, 2), residual 0. */
static void nnls_should_return_the_least_squares_solution_when_it_is_feasible(void) {
  const double A[] = {1, 0, 0, 1, 1, 1}, b[] = {1, 2, 3};
  double x[2], rn = -1;
  CHECK(setae_fit_nnls(3, 2, A, b, x, &rn) == SETAE_OK);
  CHECK_CLOSE(x[0], 1, 1e-14);
  CHECK_CLOSE(x[1], 2, 1e-14);
  CHECK(rn >= 0 && rn < 1e-14);
}

/* An active constraint: A = I (2x2), b = (1, -1). The unconstrained solution (1, -1) is
 * infeasible; the NNLS solution is x = (1, 0) with residual |(0, -1)| = 1. With a coupling
 * column: A = [1 1; 0 1; 0 0], b = (2, -1, 0): unconstrained x = (3, -1); the constrained one
 * has x2 = 0, x1 = 2 (residual 1), and the KKT multiplier w2 = a2.(b - A x) = -1 <= 0. */
static void nnls_should_hold_a_variable_at_zero_when_the_constraint_is_active(void) {
  const double A[] = {1, 0, 0, 1}, b[] = {1, -1};
  double x[2], rn = -1;
  CHECK(setae_fit_nnls(2, 2, A, b, x, &rn) == SETAE_OK);
  CHECK_CLOSE(x[0], 1, 1e-14);
  CHECK(x[1] == 0);
  CHECK_CLOSE(rn, 1, 1e-14);
  const double A2[] = {1, 1, 0, 1, 0, 0}, b2[] = {2, -1, 0};
  CHECK(setae_fit_nnls(3, 2, A2, b2, x, &rn) == SETAE_OK);
  CHECK_CLOSE(x[0], 2, 1e-14);
  CHECK(x[1] == 0);
  CHECK_CLOSE(rn, 1, 1e-14);
}

/* b = 0, and b with every column pointing against it: x = 0. */
static void nnls_should_return_zero_when_no_column_helps(void) {
  const double A[] = {1, 2, 3, 4}, b0[] = {0, 0}, bneg[] = {-1, -1};
  double x[2] = {7, 7}, rn;
  CHECK(setae_fit_nnls(2, 2, A, b0, x, &rn) == SETAE_OK);
  CHECK(x[0] == 0 && x[1] == 0);
  CHECK(setae_fit_nnls(2, 2, A, bneg, x, &rn) == SETAE_OK);
  CHECK(x[0] == 0 && x[1] == 0);
  CHECK_CLOSE(rn, sqrt(2.0), 1e-14);
}

static void nnls_should_refuse_bad_arguments(void) {
  const double A[] = {1, NAN}, b[] = {1};
  double x[2];
  CHECK(setae_fit_nnls(1, 2, A, b, x, NULL) == SETAE_ERR_INVALID);
  CHECK(setae_fit_nnls(0, 2, A, b, x, NULL) == SETAE_ERR_INVALID);
}

int main(void) {
  nnls_should_return_the_least_squares_solution_when_it_is_feasible();
  nnls_should_hold_a_variable_at_zero_when_the_constraint_is_active();
  nnls_should_return_zero_when_no_column_helps();
  nnls_should_refuse_bad_arguments();
  CHECK_DONE();
}
