// Unit tests of kairos/core/quaternion.hpp: Hamilton product, scalar first,
// q maps body -> world (v_w = q v_b q*).
//
// Fixtures are hand-derived and deliberately non-commuting, so that a
// transposed product, a conjugated convention or an x-y-z vs z-y-x Euler order
// cannot pass. Tolerances are stated in units of the double epsilon
// (eps = 2.2e-16) with the reasoning next to each.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "kairos/core/quaternion.hpp"

namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;
using kairos::core::attitude_angle;
using kairos::core::hamilton;
using kairos::core::quat_derivative_wxyz;
using kairos::core::quat_exp;
using kairos::core::quat_from_rpy;
using kairos::core::quat_from_wxyz;
using kairos::core::quat_log;
using kairos::core::quat_to_wxyz;
using kairos::core::shortest_arc;
using kairos::core::sign_continuous;
using kairos::core::skew;

constexpr double kPi = 3.14159265358979323846;
const double kHalfSqrt2 = std::sqrt(0.5);

// Component-wise results of a few flops on numbers of magnitude <= 1 are
// exact to a few ulp; 1e-15 (~4.5 eps) covers a 4-term dot product.
constexpr double kFewUlp = 1e-15;

::testing::AssertionResult QuatNear(const Quaterniond& actual, const std::array<double, 4>& wxyz, double tol) {
  const std::array<double, 4> a = quat_to_wxyz(actual);
  for (int i = 0; i < 4; ++i) {
    if (!(std::fabs(a[i] - wxyz[i]) <= tol)) {
      return ::testing::AssertionFailure() << "component " << i << " (w,x,y,z order): got (" << a[0] << ", " << a[1]
                                           << ", " << a[2] << ", " << a[3] << "), want (" << wxyz[0] << ", "
                                           << wxyz[1] << ", " << wxyz[2] << ", " << wxyz[3] << ")";
    }
  }
  return ::testing::AssertionSuccess();
}

// The same attitude, accepting the double cover (q and -q).
double AttitudeDistance(const Quaterniond& a, const Quaterniond& b) {
  return std::min((a.coeffs() - b.coeffs()).norm(), (a.coeffs() + b.coeffs()).norm());
}

Quaterniond RandomUnitQuat(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized();
}

Vector3d RandomUnitVector(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Vector3d(n(rng), n(rng), n(rng)).normalized();
}

// a = 90 deg about x = (c, c, 0, 0), b = 90 deg about y = (c, 0, c, 0), c = sqrt(1/2).
Quaterniond QuarterTurnX() { return Quaterniond(kHalfSqrt2, kHalfSqrt2, 0.0, 0.0); }
Quaterniond QuarterTurnY() { return Quaterniond(kHalfSqrt2, 0.0, kHalfSqrt2, 0.0); }

// ---------------------------------------------------------------------------
// Layout helpers

TEST(QuaternionWxyz, RoundTripsThroughScalarFirstArrays) {
  const Quaterniond q = quat_from_wxyz({0.1, -0.2, 0.3, -0.4});
  EXPECT_EQ(q.w(), 0.1);
  EXPECT_EQ(q.x(), -0.2);
  EXPECT_EQ(q.y(), 0.3);
  EXPECT_EQ(q.z(), -0.4);
  const std::array<double, 4> back = quat_to_wxyz(q);
  EXPECT_EQ(back, (std::array<double, 4>{0.1, -0.2, 0.3, -0.4}));
}

// ---------------------------------------------------------------------------
// Hamilton product

TEST(HamiltonProduct, OfQuarterTurnsAboutXThenYMatchesHandDerivation) {
  // a (x) b with a = (c,c,0,0), b = (c,0,c,0), c^2 = 1/2:
  //   w = c*c - 0            = 1/2
  //   x = a_w b_x + a_x b_w  = c*c = 1/2
  //   y = a_w b_y - a_x b_z  = c*c = 1/2
  //   z = a_x b_y - a_y b_x  = c*c = 1/2
  // (the 120 deg rotation about (1,1,1)/sqrt3 that cycles x -> y -> z).
  EXPECT_TRUE(QuatNear(hamilton(QuarterTurnX(), QuarterTurnY()), {0.5, 0.5, 0.5, 0.5}, kFewUlp));
}

TEST(HamiltonProduct, DoesNotCommuteForQuarterTurnsAboutXAndY) {
  // b (x) a: the z component becomes b_x a_y - b_y a_x = -c*c = -1/2.
  EXPECT_TRUE(QuatNear(hamilton(QuarterTurnY(), QuarterTurnX()), {0.5, 0.5, 0.5, -0.5}, kFewUlp));
}

TEST(HamiltonProduct, ComposesRotationsRightFirst) {
  // (a (x) b) v = a (b v): b takes e_x to -e_z, then a takes -e_z to +e_y.
  const Quaterniond ab = hamilton(QuarterTurnX(), QuarterTurnY());
  EXPECT_LE((ab * Vector3d::UnitX() - Vector3d::UnitY()).norm(), kFewUlp);
  EXPECT_LE((ab * Vector3d::UnitY() - Vector3d::UnitZ()).norm(), kFewUlp);
}

TEST(HamiltonProduct, EqualsEigensQuaternionProductOnRandomInputs) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    // Deliberately non-unit inputs: the product is bilinear, no normalisation
    // may be hidden in it. Entries are O(1), so 4 products summed: 1e-14
    // absolute covers |a||b| up to ~10 with a few ulp each.
    const Quaterniond a(n(rng), n(rng), n(rng), n(rng));
    const Quaterniond b(n(rng), n(rng), n(rng), n(rng));
    const Quaterniond mine = hamilton(a, b);
    const Quaterniond eigen = a * b;
    EXPECT_LE((mine.coeffs() - eigen.coeffs()).norm(), 1e-14 * (1.0 + a.norm() * b.norm())) << "sample " << i;
  }
}

TEST(HamiltonProduct, OfUnitQuaternionsIsUnitAndAssociative) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 200; ++i) {
    const Quaterniond a = RandomUnitQuat(rng), b = RandomUnitQuat(rng), c = RandomUnitQuat(rng);
    // Two products of unit quaternions: each rounds at ~2 eps per component.
    EXPECT_NEAR(hamilton(a, b).norm(), 1.0, 1e-15);
    EXPECT_LE((hamilton(hamilton(a, b), c).coeffs() - hamilton(a, hamilton(b, c)).coeffs()).norm(), 1e-15 * 4);
  }
}

// ---------------------------------------------------------------------------
// skew

TEST(Skew, TimesVectorIsTheCrossProductOfHandValues) {
  // (1,2,3) x (4,5,6) = (2*6-3*5, 3*4-1*6, 1*5-2*4) = (-3, 6, -3), exact in double.
  const Vector3d v(1.0, 2.0, 3.0), w(4.0, 5.0, 6.0);
  const Vector3d r = skew(v) * w;
  EXPECT_EQ(r, Vector3d(-3.0, 6.0, -3.0));
}

TEST(Skew, TimesVectorEqualsEigenCrossOnRandomInputsAndIsAntisymmetric) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const Vector3d v(n(rng), n(rng), n(rng)), w(n(rng), n(rng), n(rng));
    // Same two products per component in both; only summation order may
    // differ: ~2 ulp of |v||w|.
    EXPECT_LE((skew(v) * w - v.cross(w)).norm(), 1e-15 * v.norm() * w.norm());
    EXPECT_EQ(skew(v).transpose(), -skew(v));
  }
}

// ---------------------------------------------------------------------------
// exp / log

TEST(QuatExp, OfQuarterTurnAboutXIsHandValue) {
  // exp((pi/2) e_x) = (cos(pi/4), sin(pi/4), 0, 0); sin/cos are within 1 ulp.
  EXPECT_TRUE(QuatNear(quat_exp(Vector3d(kPi / 2, 0.0, 0.0)), {kHalfSqrt2, kHalfSqrt2, 0.0, 0.0}, kFewUlp));
}

TEST(QuatExp, OfZeroIsIdentityAndStaysUnitForTinyVectors) {
  EXPECT_TRUE(QuatNear(quat_exp(Vector3d::Zero()), {1.0, 0.0, 0.0, 0.0}, 0.0));
  for (double a : {1e-300, 1e-20, 1e-13, 1e-12, 1e-11, 1e-8}) {
    const Quaterniond q = quat_exp(Vector3d(a, -2.0 * a, 0.5 * a));
    // A unit quaternion built from cos/sin or normalised: norm within 2 ulp.
    EXPECT_NEAR(q.norm(), 1.0, 4.5e-16) << a;
    // First-order: vector part = rotvec / 2 (relative error ~ angle^2/24).
    EXPECT_NEAR(q.x(), 0.5 * a, 1e-15 * a) << a;
  }
}

TEST(QuatExpLog, RoundTripsRotationVectorsOfAllAnglesBelowPi) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle_dist(0.0, kPi);
  for (int i = 0; i < 2000; ++i) {
    const Vector3d axis = RandomUnitVector(rng);
    // Uniform angles plus the edges: near 0 (around the 1e-12 branch
    // switch) and near pi (where w -> 0 and the double cover matters).
    double angle = angle_dist(rng);
    if (i < 12) angle = std::pow(10.0, -1.0 - i);  // 1e-1 .. 1e-12
    if (i >= 12 && i < 20) angle = kPi - std::pow(10.0, -2.0 - (i - 12));  // pi - 1e-2 .. pi - 1e-9
    const Vector3d v = angle * axis;
    const Vector3d back = quat_log(quat_exp(v));
    // sin/cos/atan2 each within ~1 ulp; atan2 near pi/2 is well conditioned,
    // so relative error is a few eps. 1e-14 relative is ~45 eps of margin.
    EXPECT_LE((back - v).norm(), 1e-14 * std::max(angle, 1e-300)) << "angle " << angle;
  }
}

TEST(QuatLog, ReturnsTheShorterRotationBeyondPiAndForNegatedQuaternions) {
  // A rotation by pi + 0.25 about z is the rotation by pi - 0.25 about -z.
  const Vector3d v(0.0, 0.0, kPi + 0.25);
  const Vector3d back = quat_log(quat_exp(v));
  EXPECT_LE((back - Vector3d(0.0, 0.0, -(kPi - 0.25))).norm(), 1e-14);
  // -q is the same attitude: the same rotation vector.
  const Quaterniond q = quat_exp(Vector3d(0.3, -0.4, 1.2));
  const Quaterniond minus_q(-q.coeffs());
  EXPECT_LE((quat_log(minus_q) - Vector3d(0.3, -0.4, 1.2)).norm(), 1e-14);
}

TEST(QuatLog, AtExactlyPiHasAnglePiAndExpRecoversTheAttitude) {
  const Quaterniond half_turn(0.0, 0.0, 1.0, 0.0);  // pi about y
  const Vector3d v = quat_log(half_turn);
  EXPECT_NEAR(v.norm(), kPi, 1e-15 * kPi);
  EXPECT_NEAR(std::fabs(v.y()), kPi, 1e-15 * kPi);
  // exp(log q) == q up to sign; components within ~1 ulp of sin/cos(pi/2).
  EXPECT_LE(AttitudeDistance(quat_exp(v), half_turn), kFewUlp);
  const Quaterniond nearly_half_turn = quat_exp(Vector3d(0.0, kPi - 1e-10, 0.0));
  EXPECT_LE(AttitudeDistance(quat_exp(quat_log(nearly_half_turn)), nearly_half_turn), kFewUlp);
}

// ---------------------------------------------------------------------------
// attitude_angle / sign_continuous

TEST(AttitudeAngle, BetweenQuarterTurnsAboutXAndYIsOneHundredTwentyDegrees) {
  // a* (x) b = (c,-c,0,0)(c,0,c,0) has w = c^2 = 1/2 -> angle 2 acos(1/2) = 2pi/3.
  // acos at 1/2 is well conditioned (derivative -2/sqrt3): a few ulp.
  EXPECT_NEAR(attitude_angle(QuarterTurnX(), QuarterTurnY()), 2.0 * kPi / 3.0, 1e-14);
  EXPECT_NEAR(attitude_angle(Quaterniond::Identity(), QuarterTurnX()), kPi / 2.0, 1e-14);
}

TEST(AttitudeAngle, IsIndependentOfTheSignOfEitherQuaternion) {
  std::mt19937_64 rng(5);
  for (int i = 0; i < 200; ++i) {
    const Quaterniond a = RandomUnitQuat(rng), b = RandomUnitQuat(rng);
    const Quaterniond na(-a.coeffs()), nb(-b.coeffs());
    const double ref = attitude_angle(a, b);
    // |dot| is computed from the same products with flipped signs: bit-equal.
    EXPECT_EQ(attitude_angle(na, b), ref);
    EXPECT_EQ(attitude_angle(a, nb), ref);
    EXPECT_EQ(attitude_angle(na, nb), ref);
    EXPECT_GE(ref, 0.0);
    EXPECT_LE(ref, kPi);
  }
}

TEST(AttitudeAngle, NeverExceedsPiAndFoldsLargerRotations) {
  // Rotation by pi + 0.5 about x is the rotation by pi - 0.5 the other way.
  const Quaterniond q = quat_exp(Vector3d(kPi + 0.5, 0.0, 0.0));
  EXPECT_NEAR(attitude_angle(Quaterniond::Identity(), q), kPi - 0.5, 1e-14);
  EXPECT_EQ(attitude_angle(q, q), 0.0);
}

TEST(SignContinuous, PicksTheRepresentativeNearestTheReference) {
  const Quaterniond ref = QuarterTurnX();
  const Quaterniond q(-QuarterTurnX().coeffs());
  const Quaterniond s = sign_continuous(q, ref);
  EXPECT_TRUE(QuatNear(s, {kHalfSqrt2, kHalfSqrt2, 0.0, 0.0}, 0.0));
  EXPECT_TRUE(QuatNear(sign_continuous(ref, ref), {kHalfSqrt2, kHalfSqrt2, 0.0, 0.0}, 0.0));
}

// ---------------------------------------------------------------------------
// shortest_arc

TEST(ShortestArc, FromEastToNorthIsQuarterTurnAboutUp) {
  // Axis e_x x e_y = e_z, angle pi/2: (cos pi/4, 0, 0, sin pi/4).
  EXPECT_TRUE(QuatNear(shortest_arc(Vector3d::UnitX(), Vector3d::UnitY()), {kHalfSqrt2, 0.0, 0.0, kHalfSqrt2},
                       kFewUlp));
  // And the reverse turns the other way (not commutative in its arguments).
  EXPECT_TRUE(QuatNear(shortest_arc(Vector3d::UnitY(), Vector3d::UnitX()), {kHalfSqrt2, 0.0, 0.0, -kHalfSqrt2},
                       kFewUlp));
}

TEST(ShortestArc, MapsFromOntoToWithTheMinimalAngleAboutTheCrossAxis) {
  std::mt19937_64 rng(13);
  for (int i = 0; i < 1000; ++i) {
    const Vector3d from = RandomUnitVector(rng), to = RandomUnitVector(rng);
    const Quaterniond q = shortest_arc(from, to);
    // Unit inputs, a normalisation and a rotation: ~10 eps. The conditioning
    // worsens only when from ~ -to (separate test), so 1e-14 absolute.
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
    EXPECT_LE((q * from - to).norm(), 1e-14) << "sample " << i;
    // Minimal: the rotation angle equals the angle between the vectors, and
    // its axis is along from x to (w >= 0 so the angle is in [0, pi]).
    EXPECT_GE(q.w(), 0.0);
    const double between = std::atan2(from.cross(to).norm(), from.dot(to));
    EXPECT_NEAR(2.0 * std::atan2(q.vec().norm(), q.w()), between, 1e-14);
    EXPECT_GE(q.vec().dot(from.cross(to)), 0.0);
  }
}

TEST(ShortestArc, OfParallelVectorsIsIdentity) {
  const Vector3d v = Vector3d(1.0, 2.0, -2.0) / 3.0;
  EXPECT_LE(AttitudeDistance(shortest_arc(v, v), Quaterniond::Identity()), kFewUlp);
}

TEST(ShortestArc, OfAntiparallelVectorsIsAHalfTurnAboutAPerpendicularAxis) {
  std::mt19937_64 rng(17);
  std::vector<Vector3d> froms = {Vector3d::UnitX(), -Vector3d::UnitX(), Vector3d::UnitY(), Vector3d::UnitZ(),
                                 -Vector3d::UnitZ()};
  for (int i = 0; i < 100; ++i) froms.push_back(RandomUnitVector(rng));
  for (const Vector3d& from : froms) {
    const Quaterniond q = shortest_arc(from, -from);
    ASSERT_TRUE(q.coeffs().allFinite());
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
    EXPECT_NEAR(q.w(), 0.0, 1e-15);                  // a half turn
    EXPECT_NEAR(q.vec().dot(from), 0.0, 1e-15);      // about an axis perpendicular to from
    EXPECT_LE((q * from + from).norm(), 1e-14);      // which does take from to -from
  }
  // Deterministic: the same input gives bit-identical output.
  const Vector3d f = Vector3d(0.6, 0.0, 0.8);
  EXPECT_EQ(shortest_arc(f, -f).coeffs(), shortest_arc(f, -f).coeffs());
}

TEST(ShortestArc, OfNearlyAntiparallelVectorsStillMapsFromOntoTo) {
  // to = -from tilted by 1e-3 rad: 1 + c ~ 5e-7. The half-angle formula loses
  // ~eps / sqrt(1 + c) ~ 3e-13 there; 1e-11 bounds it with margin.
  std::mt19937_64 rng(19);
  for (int i = 0; i < 100; ++i) {
    const Vector3d from = RandomUnitVector(rng);
    Vector3d perp = from.cross(RandomUnitVector(rng)).normalized();
    const Vector3d to = (-from * std::cos(1e-3) + perp * std::sin(1e-3)).normalized();
    const Quaterniond q = shortest_arc(from, to);
    EXPECT_LE((q * from - to).norm(), 1e-11);
    EXPECT_NEAR(2.0 * std::atan2(q.vec().norm(), q.w()), kPi - 1e-3, 1e-11);
  }
}

// ---------------------------------------------------------------------------
// Attitude kinematics, eq. (8)

TEST(QuatDerivative, AtIdentityIsHalfTheRate) {
  // q' = 1/2 (1,0,0,0) (x) (0, w) = (0, w/2): exact in binary.
  const Eigen::Vector4d d = quat_derivative_wxyz(Quaterniond::Identity(), Vector3d(2.0, -4.0, 6.0));
  EXPECT_EQ(d, Eigen::Vector4d(0.0, 1.0, -2.0, 3.0));
}

TEST(QuatDerivative, UsesBodyRatesOnTheRight) {
  // q = 90 deg about x, w = e_y (body): q' = 1/2 q (x) (0, e_y)
  //   = 1/2 (c,c,0,0)(0,0,1,0) = 1/2 (0, 0, c, c).
  // The world-rate form 1/2 (0,w) (x) q would give 1/2 (0, 0, c, -c).
  const Eigen::Vector4d d = quat_derivative_wxyz(QuarterTurnX(), Vector3d::UnitY());
  EXPECT_NEAR(d[0], 0.0, kFewUlp);
  EXPECT_NEAR(d[1], 0.0, kFewUlp);
  EXPECT_NEAR(d[2], 0.5 * kHalfSqrt2, kFewUlp);
  EXPECT_NEAR(d[3], 0.5 * kHalfSqrt2, kFewUlp);
}

TEST(QuatDerivative, MatchesCentralFiniteDifferencesOfTheExactSolution) {
  // For constant body rate w the exact solution of q' = 1/2 q (x) (0,w) is
  // q(t) = q0 (x) exp(w t), with |q'''| = (|w|/2)^3. Central differences with
  // h = 1e-5 have truncation error h^2 |q'''| / 6 = h^2 |w|^3 / 48 (up to
  // 2e-9 for |w| ~ 10) and rounding ~ 2 eps / (2h) ~ 2e-11 per component. The
  // bound is twice the truncation term plus 1e-10 for rounding; a wrong sign
  // or factor in q' is off by O(|w|).
  std::mt19937_64 rng(23);
  std::normal_distribution<double> n(0.0, 2.0);
  const double h = 1e-5;
  for (int i = 0; i < 200; ++i) {
    const Quaterniond q0 = RandomUnitQuat(rng);
    const Vector3d w(n(rng), n(rng), n(rng));
    const Quaterniond qp = q0 * quat_exp(w * h), qm = q0 * quat_exp(-w * h);
    const Eigen::Vector4d fd = (Eigen::Vector4d(qp.w(), qp.x(), qp.y(), qp.z()) -
                                Eigen::Vector4d(qm.w(), qm.x(), qm.y(), qm.z())) /
                               (2.0 * h);
    const Eigen::Vector4d d = quat_derivative_wxyz(q0, w);
    const double tol = 2.0 * h * h * std::pow(w.norm(), 3) / 48.0 + 1e-10;
    EXPECT_LE((d - fd).norm(), tol) << "sample " << i;
    // And it is tangent to the unit sphere: q . q' = 0 (a few ulp of |w|).
    EXPECT_NEAR(d.dot(Eigen::Vector4d(q0.w(), q0.x(), q0.y(), q0.z())), 0.0, 1e-15 * (1.0 + w.norm()));
  }
}

// ---------------------------------------------------------------------------
// Euler angles

TEST(QuatFromRpy, RollAndYawQuarterTurnsGiveTheHandComputedCyclicRotation) {
  // R = Rz(90) Rx(90): Rx takes body y -> z, z -> -y; then Rz takes x -> y,
  // y -> -x. Columns (images of body axes): x_b -> e_y, y_b -> e_z, z_b -> e_x,
  // i.e. the 120 deg turn about (1,1,1): q = (1/2, 1/2, 1/2, 1/2).
  // The other order, Rx(90) Rz(90), gives (1/2, 1/2, -1/2, 1/2) instead.
  const Quaterniond q = quat_from_rpy(kPi / 2, 0.0, kPi / 2);
  EXPECT_LE(AttitudeDistance(q, Quaterniond(0.5, 0.5, 0.5, 0.5)), kFewUlp);
  EXPECT_LE((q * Vector3d::UnitX() - Vector3d::UnitY()).norm(), kFewUlp);
  EXPECT_LE((q * Vector3d::UnitZ() - Vector3d::UnitX()).norm(), kFewUlp);
}

TEST(QuatFromRpy, MatchesTheZyxDirectionCosineMatrixForGenericAngles) {
  // Closed-form ZYX (yaw psi, pitch theta, roll phi) DCM, body -> world:
  //  [ cps cth, cps sth sph - sps cph, cps sth cph + sps sph ]
  //  [ sps cth, sps sth sph + cps cph, sps sth cph - cps sph ]
  //  [   -sth ,          cth sph     ,          cth cph      ]
  const double phi = 0.3, th = -0.7, psi = 2.1;  // distinct, so any order swap fails
  const double cph = std::cos(phi), sph = std::sin(phi), cth = std::cos(th), sth = std::sin(th),
               cps = std::cos(psi), sps = std::sin(psi);
  Eigen::Matrix3d expected;
  expected << cps * cth, cps * sth * sph - sps * cph, cps * sth * cph + sps * sph,  //
      sps * cth, sps * sth * sph + cps * cph, sps * sth * cph - cps * sph,          //
      -sth, cth * sph, cth * cph;
  const Eigen::Matrix3d R = quat_from_rpy(phi, th, psi).toRotationMatrix();
  // Products of three O(1) trig values and a quaternion->matrix conversion:
  // each entry within ~10 eps; 1e-14 absolute.
  EXPECT_LE((R - expected).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(QuatFromRpy, YawAloneTurnsBodyForwardTowardNorth) {
  // ENU: yaw +90 deg points body x (forward) at world y (north).
  const Quaterniond q = quat_from_rpy(0.0, 0.0, kPi / 2);
  EXPECT_LE((q * Vector3d::UnitX() - Vector3d::UnitY()).norm(), kFewUlp);
}

}  // namespace
