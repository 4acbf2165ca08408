// SPDX-License-Identifier: Apache-2.0
// DenseQp (linalg/dense_qp.hpp) against two references that do not share its method: the optimum found by
// enumerating every active set (the KKT system of each solved with Eigen's FullPivLU, the one that is
// primal and dual feasible kept: a strictly convex QP has exactly one), for small problems; and the KKT
// conditions themselves (stationarity, primal and dual feasibility, complementarity: sufficient for a
// convex QP) for 8 variables and 32 rows, and for the damper mode's problem (8 variables, 18 rows, 16 simple
// bounds, in a solver of 32 rows). Also the factored form, infeasible constraints, the iteration cap, the warm start, and float and
// Q31.32 against double (from H and g, and in the damper mode's factored forms with a box). A problem with
// fewer rows than the solver holds passes its row count, as the controller does: one solver size per
// variable count and scalar keeps this file's compile time (each size is a separate instantiation).
#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "ntoa/linalg/dense_qp.hpp"
#include "ntoa/scalar/fixed_eigen.hpp"

#include <CppUTest/TestHarness.h>

namespace {

template <int N, int M>
struct Problem {
  Eigen::Matrix<double, N, N> h;
  Eigen::Matrix<double, N, 1> g;
  Eigen::Matrix<double, M, N> c;
  Eigen::Matrix<double, M, 1> b;
};

// The damper mode's H = J^T J + mu I for a random 3 x N task Jacobian, g = -(J^T v + mu J^+ v) (the minimum
// near J^+ v), rows of random unit normals through a random feasible point (so the constraints can all hold).
template <int N, int M>
Problem<N, M> random_problem(std::mt19937_64& rng, int rows) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  Problem<N, M> p;
  Eigen::Matrix<double, 3, N> jac;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < N; ++k) jac(i, k) = normal(rng);
  const double mu = 1e-2;
  p.h = jac.transpose() * jac + mu * Eigen::Matrix<double, N, N>::Identity();
  Eigen::Vector3d v(normal(rng), normal(rng), normal(rng));
  const Eigen::Matrix<double, N, 1> min_norm = jac.completeOrthogonalDecomposition().solve(v);
  p.g = -(jac.transpose() * v + mu * min_norm);
  Eigen::Matrix<double, N, 1> feasible;
  for (int k = 0; k < N; ++k) feasible(k) = 0.5 * normal(rng);
  p.c.setZero();
  p.b.setZero();
  for (int i = 0; i < rows; ++i) {
    Eigen::Matrix<double, N, 1> n;
    for (int k = 0; k < N; ++k) n(k) = normal(rng);
    p.c.row(i) = n.normalized().transpose();
    p.b(i) = p.c.row(i).dot(feasible) - uniform(rng);  // feasible by a margin in [0, 1)
  }
  return p;
}

// The optimum by enumeration of the active sets (rows <= 12): for each subset A, the KKT system
// [H -C_A^T; C_A 0] [x; l] = [-g; b_A]; the solution that is feasible with l >= 0 is the optimum.
template <int N, int M>
bool enumerated_optimum(const Problem<N, M>& p, int rows, Eigen::Matrix<double, N, 1>& best) {
  bool found = false;
  double best_cost = 0;
  for (unsigned mask = 0; mask < (1u << rows); ++mask) {
    const int q = __builtin_popcount(mask);
    if (q > N) continue;
    Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(N + q, N + q);
    Eigen::VectorXd rhs(N + q);
    kkt.topLeftCorner(N, N) = p.h;
    rhs.head(N) = -p.g;
    int k = 0;
    for (int i = 0; i < rows; ++i) {
      if ((mask & (1u << i)) == 0) continue;
      kkt.block(0, N + k, N, 1) = -p.c.row(i).transpose();
      kkt.block(N + k, 0, 1, N) = p.c.row(i);
      rhs(N + k) = p.b(i);
      ++k;
    }
    Eigen::FullPivLU<Eigen::MatrixXd> lu(kkt);
    if (lu.rank() < N + q) continue;
    const Eigen::VectorXd sol = lu.solve(rhs);
    const Eigen::Matrix<double, N, 1> x = sol.head(N);
    if ((sol.tail(q).array() < -1e-9).any()) continue;
    if (((p.c.topRows(rows) * x - p.b.head(rows)).array() < -1e-9).any()) continue;
    const double cost = 0.5 * x.dot(p.h * x) + p.g.dot(x);
    if (!found || cost < best_cost) {
      best = x;
      best_cost = cost;
      found = true;
    }
  }
  return found;
}

// The largest violation of the KKT conditions at (x, multipliers).
template <int N, int M, typename Qp>
double kkt_residual(const Problem<N, M>& p, int rows, const Eigen::Matrix<double, N, 1>& x, const Qp& qp) {
  Eigen::Matrix<double, N, 1> stationarity = p.h * x + p.g;
  double worst = 0;
  for (int i = 0; i < rows; ++i) {
    const double l = ntoa::to_double(qp.multiplier(i));
    const double s = p.c.row(i).dot(x) - p.b(i);
    stationarity -= l * p.c.row(i).transpose();
    worst = std::max({worst, -l, -s, std::fabs(l * s)});
  }
  return std::max(worst, stationarity.cwiseAbs().maxCoeff());
}

template <typename Scalar, int N, int M>
ntoa::QpStatus solve_in(ntoa::DenseQp<Scalar, N, M>& qp, const Problem<N, M>& p, int rows,
                        Eigen::Matrix<double, N, 1>& x) {
  ntoa::Vector<Scalar, N> xs;
  const ntoa::QpStatus s = qp.solve(ntoa::scalar_cast<Scalar>(p.h), ntoa::scalar_cast<Scalar>(p.g),
                                    ntoa::scalar_cast<Scalar>(p.c), ntoa::scalar_cast<Scalar>(p.b), rows, xs);
  x = ntoa::scalar_cast<double>(xs);
  return s;
}

}  // namespace

TEST_GROUP(DenseQp){};

TEST(DenseQp, SevenVariablesMatchTheEnumeratedOptimumWithin1e10) {
  std::mt19937_64 rng(11);
  double worst = 0;
  int most_active = 0, most_iterations = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int rows = 1 + trial % 12;
    const auto p = random_problem<7, 24>(rng, rows);
    Eigen::Matrix<double, 7, 1> reference = Eigen::Matrix<double, 7, 1>::Zero(), x = reference;
    CHECK_TRUE(enumerated_optimum(p, rows, reference));
    ntoa::DenseQp<double, 7, 24> qp;
    CHECK_TRUE(solve_in(qp, p, rows, x) == ntoa::QpStatus::optimal);
    worst = std::max(worst, (x - reference).cwiseAbs().maxCoeff());
    most_active = std::max(most_active, qp.active_count());
    most_iterations = std::max(most_iterations, qp.iterations());
  }
  std::printf(
      "\n  300 problems of 7 variables, 1-12 constraints: max |x - x_enumerated| = %.2e, up to %d active, %d "
      "iterations",
      worst, most_active, most_iterations);
  CHECK(worst < 1e-10);
  CHECK(most_active >= 4);  // the family exercises real active sets, not only the unconstrained optimum
}

TEST(DenseQp, EightVariablesAndThirtyTwoConstraintsMeetTheKktConditions) {
  std::mt19937_64 rng(12);
  double worst = 0;
  int most_iterations = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const auto p = random_problem<8, 32>(rng, 32);
    Eigen::Matrix<double, 8, 1> x;
    ntoa::DenseQp<double, 8, 32> qp;
    CHECK_TRUE(solve_in(qp, p, 32, x) == ntoa::QpStatus::optimal);
    worst = std::max(worst, kkt_residual(p, 32, x, qp));
    most_iterations = std::max(most_iterations, qp.iterations());
  }
  std::printf("\n  300 problems of 8 variables, 32 constraints: KKT residual <= %.2e, at most %d iterations (cap %d)",
              worst, most_iterations, ntoa::DenseQp<double, 8, 32>::kMaxIterations);
  CHECK(worst < 1e-10);
}

// The factored form (solve_factored: H as a factor F with F F^T = H^-1, g as the unconstrained minimum) is
// the same QP: given Eigen's symmetric H^-1/2 (an eigendecomposition, not the solver's Cholesky factor), it
// meets the enumerated optimum as solve(H, g) does; a non-finite factor is refused.
TEST(DenseQp, TheFactoredFormSolvesTheSameQpFromAnySquareRootOfTheInverse) {
  std::mt19937_64 rng(15);
  double worst = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int rows = 1 + trial % 12;
    const auto p = random_problem<7, 24>(rng, rows);
    Eigen::Matrix<double, 7, 1> reference = Eigen::Matrix<double, 7, 1>::Zero(), x;
    CHECK_TRUE(enumerated_optimum(p, rows, reference));
    const Eigen::Matrix<double, 7, 7> factor =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 7, 7>>(p.h).operatorInverseSqrt();
    const Eigen::Matrix<double, 7, 1> minimum = -p.h.ldlt().solve(p.g);
    ntoa::DenseQp<double, 7, 24> qp;
    CHECK_TRUE(qp.solve_factored(factor, minimum, p.c, p.b, rows, x) == ntoa::QpStatus::optimal);
    worst = std::max(worst, (x - reference).cwiseAbs().maxCoeff());
  }
  std::printf("\n  300 problems from H^-1/2 and the unconstrained minimum: max |x - x_enumerated| = %.2e", worst);
  CHECK(worst < 1e-10);
  Eigen::Matrix2d bad = Eigen::Matrix2d::Identity();
  bad(1, 0) = std::numeric_limits<double>::quiet_NaN();
  Eigen::Matrix<double, 4, 2> c = Eigen::Matrix<double, 4, 2>::Zero();
  Eigen::Vector4d b = Eigen::Vector4d::Zero();
  c(0, 0) = 1.0;
  b(0) = 1.0;
  Eigen::Vector2d x;
  ntoa::DenseQp<double, 2, 4> qp;
  CHECK_TRUE(qp.solve_factored(bad, Eigen::Vector2d::Zero(), c, b, 1, x) == ntoa::QpStatus::not_positive_definite);
  CHECK_TRUE(qp.solve_factored(Eigen::Matrix2d::Identity(), Eigen::Vector2d::Zero(), c, b, 1, x) ==
             ntoa::QpStatus::optimal);
  DOUBLES_EQUAL(1.0, x(0), 1e-15);
}

// Simple bounds beside the rows (the damper mode's joint velocity bounds): the KKT conditions with the bounds'
// multipliers (stationarity H x + g = sum l_i c_i + sum (l_lower_j - l_upper_j) e_j), for 8 variables, 18 rows and
// 16 bounds through a feasible point inside the box; and the bounds do bind.
TEST(DenseQp, SimpleBoundsHoldBesideTheRowsAndMeetTheKktConditions) {
  using Qp = ntoa::DenseQp<double, 8, 32>;
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  double worst = 0;
  int binding = 0;
  for (int trial = 0; trial < 300; ++trial) {
    auto p = random_problem<8, 32>(rng, 18);
    Qp::Box box;
    box.count = 8;
    for (int j = 0; j < 8; ++j) {
      box.lower(j) = -0.2 - uniform(rng);
      box.upper(j) = 0.2 + uniform(rng);
    }
    Eigen::Matrix<double, 8, 1> inside;  // the rows through a point strictly inside the box, by a margin
    for (int j = 0; j < 8; ++j) inside(j) = 0.1 * (2 * uniform(rng) - 1);
    for (int i = 0; i < 18; ++i) p.b(i) = p.c.row(i).dot(inside) - uniform(rng);
    const Eigen::Matrix<double, 8, 8> factor =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 8, 8>>(p.h).operatorInverseSqrt();
    Eigen::Matrix<double, 8, 1> x;
    Qp qp;
    CHECK_TRUE(qp.solve_factored(factor, -p.h.ldlt().solve(p.g), box, p.c, p.b, 18, x) == ntoa::QpStatus::optimal);
    Eigen::Matrix<double, 8, 1> stationarity = p.h * x + p.g;
    double r = 0;
    for (int i = 0; i < 18; ++i) {
      const double l = qp.multiplier(i), slack = p.c.row(i).dot(x) - p.b(i);
      stationarity -= l * p.c.row(i).transpose();
      r = std::max({r, -l, -slack, std::fabs(l * slack)});
    }
    for (int j = 0; j < 8; ++j) {
      const double lu = qp.multiplier(Qp::upper_bound(j)), ll = qp.multiplier(Qp::lower_bound(j));
      const double su = box.upper(j) - x(j), sl = x(j) - box.lower(j);
      stationarity(j) -= ll - lu;
      r = std::max({r, -lu, -ll, -su, -sl, std::fabs(lu * su), std::fabs(ll * sl)});
      binding += (lu > 0 || ll > 0) ? 1 : 0;
    }
    worst = std::max({worst, r, stationarity.cwiseAbs().maxCoeff()});
  }
  std::printf("\n  300 problems of 8 variables, 18 rows, 16 bounds: KKT residual <= %.2e, %d binding bounds", worst,
              binding);
  CHECK(worst < 1e-10);
  CHECK(binding > 100);
}

TEST(DenseQp, ContradictoryConstraintsAreInfeasibleAndABadHessianIsRefused) {
  ntoa::DenseQp<double, 2, 4> qp;
  const Eigen::Matrix2d h = Eigen::Matrix2d::Identity();
  Eigen::Matrix<double, 4, 2> c = Eigen::Matrix<double, 4, 2>::Zero();
  Eigen::Vector4d b = Eigen::Vector4d::Zero();
  c(0, 0) = 1;  // x0 >= 1
  b(0) = 1;
  c(1, 0) = -1;  // x0 <= 0
  Eigen::Vector2d x;
  CHECK_TRUE(qp.solve(h, Eigen::Vector2d::Zero(), c, b, 2, x) == ntoa::QpStatus::infeasible);
  // One of the two alone is feasible.
  CHECK_TRUE(qp.solve(h, Eigen::Vector2d::Zero(), c, b, 1, x) == ntoa::QpStatus::optimal);
  DOUBLES_EQUAL(1.0, x(0), 1e-15);
  Eigen::Matrix2d indefinite = h;
  indefinite(1, 1) = -1;
  CHECK_TRUE(qp.solve(indefinite, Eigen::Vector2d::Zero(), c, b, 1, x) == ntoa::QpStatus::not_positive_definite);
}

TEST(DenseQp, TheIterationCapStopsWithItsStatus) {
  // x >= 1 in each of 4 coordinates from the origin: four additions.
  Eigen::Matrix4d h = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d c = Eigen::Matrix4d::Identity();
  Eigen::Vector4d b = Eigen::Vector4d::Ones(), x;
  ntoa::DenseQp<double, 4, 4, 3> capped;
  CHECK_TRUE(capped.solve(h, Eigen::Vector4d::Zero(), c, b, 4, x) == ntoa::QpStatus::iteration_cap);
  ntoa::DenseQp<double, 4, 4, 4> enough;
  CHECK_TRUE(enough.solve(h, Eigen::Vector4d::Zero(), c, b, 4, x) == ntoa::QpStatus::optimal);
  CHECK(x.isApproxToConstant(1.0, 1e-15));
  LONGS_EQUAL(4, enough.iterations());
}

// A control loop's QP moves little between steps: warm, the active rows are tried first and the solve
// needs no more additions and drops than cold, and fewer on the family's average.
TEST(DenseQp, TheWarmStartAddsLastStepsActiveRowsFirst) {
  std::mt19937_64 rng(13);
  long cold_total = 0, warm_total = 0;
  for (int trial = 0; trial < 100; ++trial) {
    auto p = random_problem<7, 24>(rng, 24);
    ntoa::DenseQp<double, 7, 24> warm;
    Eigen::Matrix<double, 7, 1> x, x_cold;
    CHECK_TRUE(solve_in(warm, p, 24, x) == ntoa::QpStatus::optimal);
    p.g += 1e-3 * Eigen::Matrix<double, 7, 1>::Ones();  // the next step's task
    ntoa::DenseQp<double, 7, 24> cold;
    CHECK_TRUE(solve_in(warm, p, 24, x) == ntoa::QpStatus::optimal);
    CHECK_TRUE(solve_in(cold, p, 24, x_cold) == ntoa::QpStatus::optimal);
    CHECK((x - x_cold).cwiseAbs().maxCoeff() < 1e-10);
    warm_total += warm.iterations();
    cold_total += cold.iterations();
  }
  std::printf("\n  100 perturbed problems: %ld additions and drops warm, %ld cold", warm_total, cold_total);
  CHECK(warm_total < cold_total);
}

// Rounding in a scalar of unit roundoff eps moves the solution by about cond(H) eps |x| (cond(H) up to a few
// thousand in this family: mu = 1e-2 against J^T J): each solve is held to 10 times that, for float's eps
// and for Q31.32's 2^-32 steps.
TEST(DenseQp, FloatAndFixedPointSolveAsDoubleDoesWithinConditionTimesRoundoff) {
  std::mt19937_64 rng(14);
  double worst_float = 0, worst_fixed = 0, ratio_float = 0, ratio_fixed = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const auto p = random_problem<7, 24>(rng, 16);
    Eigen::Matrix<double, 7, 1> xd, xf, xq;
    ntoa::DenseQp<double, 7, 24> qd;
    ntoa::DenseQp<float, 7, 24> qf;
    ntoa::DenseQp<ntoa::Q32, 7, 24> qq;
    CHECK_TRUE(solve_in(qd, p, 16, xd) == ntoa::QpStatus::optimal);
    CHECK_TRUE(solve_in(qf, p, 16, xf) == ntoa::QpStatus::optimal);
    CHECK_TRUE(solve_in(qq, p, 16, xq) == ntoa::QpStatus::optimal);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 7, 7>> eig(p.h);
    const double scale = eig.eigenvalues().maxCoeff() / eig.eigenvalues().minCoeff() * (1.0 + xd.cwiseAbs().maxCoeff());
    const double e_float = (xf - xd).cwiseAbs().maxCoeff(), e_fixed = (xq - xd).cwiseAbs().maxCoeff();
    worst_float = std::max(worst_float, e_float);
    worst_fixed = std::max(worst_fixed, e_fixed);
    ratio_float = std::max(ratio_float, e_float / (scale * static_cast<double>(std::numeric_limits<float>::epsilon())));
    ratio_fixed = std::max(ratio_fixed, e_fixed / (scale * std::ldexp(1.0, -32)));
  }
  std::printf(
      "\n  200 problems of 7 x 16: max |x - x_double| = %.2e (float), %.2e (Q31.32); at most %.2f and %.2f times "
      "cond(H) (1 + |x|) eps",
      worst_float, worst_fixed, ratio_float, ratio_fixed);
  CHECK(ratio_float < 10.0);
  CHECK(ratio_fixed < 10.0);
}

// The damper mode's forms against double, with a box: Q31.32 given the factor (H / mu)^-1/2 (mu = 0.01,
// entries within [-1, 1]), float H^-1/2 (clearance_constraint.hpp); half the problems with a short row in
// H's stiffest direction (|c| = 0.1), violated at the unconstrained minimum. At H / mu's scale float's
// absolute threshold (1024 ulp) would call that row dependent and the solve infeasible (seen: it does).
TEST(DenseQp, TheDamperModesFactorsAndABoxSolveInFloatAndFixedPointAsInDouble) {
  using Qd = ntoa::DenseQp<double, 7, 24>;
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double mu = 1e-2;
  double worst_float = 0, worst_fixed = 0;  // as multiples of cond(H) (1 + |x|) eps
  double worst_violation_float = 0, worst_violation_fixed = 0;
  for (int trial = 0; trial < 200; ++trial) {
    auto p = random_problem<7, 24>(rng, 16);
    const Eigen::Matrix<double, 7, 1> minimum = -p.h.ldlt().solve(p.g);
    Eigen::Matrix<double, 7, 1> inside;  // every row through a point inside the box, by a margin
    for (int j = 0; j < 7; ++j) inside(j) = 0.1 * (2 * uniform(rng) - 1);
    for (int i = 0; i < 16; ++i) p.b(i) = p.c.row(i).dot(inside) - uniform(rng);
    if (trial % 2 == 0) {  // the short stiff row, half way from the minimum to the inside point
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 7, 7>> eig(p.h);
      p.c.row(0) = 0.1 * eig.eigenvectors().col(6).transpose();
      if (p.c.row(0).dot(inside - minimum) < 0) p.c.row(0) *= -1;
      p.b(0) = p.c.row(0).dot(0.5 * (minimum + inside));
    }
    const Eigen::Matrix<double, 7, 7> factor =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 7, 7>>(p.h).operatorInverseSqrt();
    Qd::Box box;
    box.count = 7;
    for (int j = 0; j < 7; ++j) {
      box.lower(j) = -2.0 - uniform(rng);
      box.upper(j) = 2.0 + uniform(rng);
    }
    Eigen::Matrix<double, 7, 1> xd;
    Qd qd;
    CHECK_TRUE(qd.solve_factored(factor, minimum, box, p.c, p.b, 16, xd) == ntoa::QpStatus::optimal);
    const auto in = [&](auto scalar, double factor_scale, Eigen::Matrix<double, 7, 1>& x) {
      using S = decltype(scalar);
      ntoa::DenseQp<S, 7, 24> q;
      typename ntoa::DenseQp<S, 7, 24>::Box b;
      b.lower = ntoa::scalar_cast<S>(box.lower);
      b.upper = ntoa::scalar_cast<S>(box.upper);
      b.count = 7;
      ntoa::Vector<S, 7> xs;
      const ntoa::QpStatus status = q.solve_factored(
          ntoa::scalar_cast<S>(Eigen::Matrix<double, 7, 7>(factor_scale * factor)), ntoa::scalar_cast<S>(minimum), b,
          ntoa::scalar_cast<S>(p.c), ntoa::scalar_cast<S>(p.b), 16, xs);
      x = ntoa::scalar_cast<double>(xs);
      return status;
    };
    Eigen::Matrix<double, 7, 1> xf, xq;
    CHECK_TRUE(in(0.0f, 1.0, xf) == ntoa::QpStatus::optimal);
    CHECK_TRUE(in(ntoa::Q32(0), std::sqrt(mu), xq) == ntoa::QpStatus::optimal);
    // Every row and bound holds, to the scalar's rounding.
    worst_violation_float =
        std::max(worst_violation_float, -std::min((p.c.topRows(16) * xf - p.b.head(16)).minCoeff(),
                                                  (xf - box.lower).cwiseMin(box.upper - xf).minCoeff()));
    worst_violation_fixed =
        std::max(worst_violation_fixed, -std::min((p.c.topRows(16) * xq - p.b.head(16)).minCoeff(),
                                                  (xq - box.lower).cwiseMin(box.upper - xq).minCoeff()));
    if (trial % 2 == 0) continue;  // the short row's problems: the solution's sensitivity is not the bound below
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 7, 7>> eig(p.h);
    const double scale = eig.eigenvalues().maxCoeff() / eig.eigenvalues().minCoeff() * (1.0 + xd.cwiseAbs().maxCoeff());
    worst_float = std::max(worst_float, (xf - xd).cwiseAbs().maxCoeff() /
                                            (scale * static_cast<double>(std::numeric_limits<float>::epsilon())));
    worst_fixed = std::max(worst_fixed, (xq - xd).cwiseAbs().maxCoeff() / (scale * std::ldexp(1.0, -32)));
  }
  std::printf(
      "\n  200 problems in the damper mode's forms (box; half with a short stiff row): all optimal, rows and bounds "
      "held "
      "to %.1e (float) and %.1e (Q31.32); without the short row |x - x_double| at most %.2f and %.2f times cond(H) (1 "
      "+ |x|) eps",
      worst_violation_float, worst_violation_fixed, worst_float, worst_fixed);
  CHECK(worst_violation_float < 1e-4);
  CHECK(worst_violation_fixed < 1e-6);
  CHECK(worst_float < 10.0);
  CHECK(worst_fixed < 10.0);
}

// A constraint whose normal has two components below 1.5e-5: in Q31.32 their squares sum to zero, and the
// rotation that folds them into the active set divided by that sum (it saturated and the solve ended
// infeasible on the damper mode's rows). minimise |x|^2 / 2 subject to x_0 + 1e-6 (x_1 + x_2) >= 1.
TEST(DenseQp, FixedPointFoldsTinyNormalComponentsWithoutDividingByZero) {
  Problem<3, 1> p;
  p.h.setIdentity();
  p.g.setZero();
  p.c << 1.0, 1e-6, 1e-6;
  p.b << 1.0;
  const Eigen::Vector3d exact = p.c.row(0).transpose() / p.c.row(0).squaredNorm();
  Eigen::Vector3d xq, xf;
  ntoa::Q32::clear_saturation();
  ntoa::DenseQp<ntoa::Q32, 3, 1> qq;
  ntoa::DenseQp<float, 3, 1> qf;
  CHECK_TRUE(solve_in(qq, p, 1, xq) == ntoa::QpStatus::optimal);
  CHECK_TRUE(solve_in(qf, p, 1, xf) == ntoa::QpStatus::optimal);
  CHECK_FALSE(ntoa::Q32::saturation_occurred());
  CHECK((xq - exact).cwiseAbs().maxCoeff() < 1e-8);
  CHECK((xf - exact).cwiseAbs().maxCoeff() < 1e-6);
}
