// Pinocchio timing of RNEA / CRBA / ABA on a PUMA 560 built from the standard-DH table of
// controller/src/robot/presets.rs (fn puma560_links). Header-only use of the
// algorithms (PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION not defined => everything is compiled
// here with this TU's flags), unless -DUSE_LIB is given (then the extern-template
// instantiations in libpinocchio_default.so are used for the calls with Eigen::Ref args).
//
// usage: bench {rnea|crba|crba_sym|crba_world|aba|aba_world|fdchol|fdchol_sym_check|nle|dump|check} N
#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/cholesky.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <cstdint>

using namespace pinocchio;

struct Link {
  double d, a, alpha, mass;
  double com[3];
  double inertia[3];
  double jm, gear;
};

// d, a, alpha, mass, com, inertia(diag), jm, gear  -- copied from presets.rs puma560_links()
static const Link PUMA[6] = {
    {0.67183, 0.0, M_PI / 2, 0.0, {0.0, 0.0, 0.0}, {0.0, 0.35, 0.0}, 200e-6, -62.6111},
    {0.0, 0.4318, 0.0, 17.4, {-0.3638, 0.006, 0.2275}, {0.13, 0.524, 0.539}, 200e-6, 107.815},
    {0.15005, 0.0203, -M_PI / 2, 4.8, {-0.0203, -0.0141, 0.070}, {0.066, 0.086, 0.0125}, 200e-6, -53.7063},
    {0.4318, 0.0, M_PI / 2, 0.82, {0.0, 0.019, 0.0}, {1.8e-3, 1.3e-3, 1.8e-3}, 33e-6, 76.0364},
    {0.0, 0.0, -M_PI / 2, 0.34, {0.0, 0.0, 0.0}, {0.3e-3, 0.4e-3, 0.3e-3}, 33e-6, 71.923},
    {0.0, 0.0, 0.0, 0.09, {0.0, 0.0, 0.032}, {0.15e-3, 0.15e-3, 0.04e-3}, 33e-6, 76.686},
};

// Standard DH: A_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i). Joint i rotates about z_{i-1}.
// Pinocchio joint frame J_i := F_{i-1} * Rz(q_i). Then J_i = J_{i-1} * X_{i-1} * Rz(q_i) with
// X_k = Tz(d_k) Tx(a_k) Rx(alpha_k) = SE3(Rx(alpha_k), [a_k, 0, d_k]); X_0 := identity (base).
// Link i's COM/inertia are given in F_i = J_i * X_i, so body inertia in J_i = X_i.act(I_i).
static SE3 dhX(const Link &l) {
  Eigen::Matrix3d R = Eigen::AngleAxisd(l.alpha, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return SE3(R, Eigen::Vector3d(l.a, 0.0, l.d));
}

static Model buildPuma(bool manipulator) {
  Model model;
  if (manipulator) {
    std::fprintf(stderr, "manipulator() not compiled in\n");
    std::exit(2);
  }
  JointIndex parent = 0;
  SE3 placement = SE3::Identity();
  for (int i = 0; i < 6; ++i) {
    const Link &l = PUMA[i];
    char name[16];
    std::snprintf(name, sizeof name, "j%d", i + 1);
    JointIndex j = model.addJoint(parent, JointModelRZ(), placement, name);
    Eigen::Matrix3d I = Eigen::Vector3d(l.inertia[0], l.inertia[1], l.inertia[2]).asDiagonal();
    Inertia Ii(l.mass, Eigen::Vector3d(l.com[0], l.com[1], l.com[2]), I);
    model.appendBodyToJoint(j, dhX(l).act(Ii), SE3::Identity());
    placement = dhX(l);
    parent = j;
  }
  for (int i = 0; i < 6; ++i)
    model.armature[i] = PUMA[i].gear * PUMA[i].gear * PUMA[i].jm;
  model.gravity.linear(Eigen::Vector3d(0, 0, -9.81));
  return model;
}

template<typename T> static inline void clobber(const T *p) {
  asm volatile("" : : "g"(p) : "memory");
}

volatile double sink;

int main(int argc, char **argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s what N\n", argv[0]);
    return 2;
  }
  const char *what = argv[1];
  long iters = std::atol(argv[2]);
  Model model = buildPuma(false);
  Data data(model);
  Eigen::VectorXd q(6), v(6), a(6), tau(6), y(6);
  q << 0.0, M_PI / 4, M_PI, 0.0, M_PI / 4, 0.0;
  v.setConstant(0.5);
  a.setConstant(1.0);
#ifdef USE_LIB
  typedef Eigen::Ref<const Eigen::VectorXd> CR;
#define Q CR(q)
#define V CR(v)
#define A CR(a)
#define TAU CR(tau)
#else
#define Q q
#define V v
#define A a
#define TAU tau
#endif
  tau = rnea(model, data, q, v, a);  // like ours: fd driven by tau = rnea(q, v, a)

  if (!std::strcmp(what, "check")) {
    crba(model, data, q);
    data.M.triangularView<Eigen::StrictlyLower>() = data.M.transpose().triangularView<Eigen::StrictlyLower>();
    std::printf("tau = "); for (int i = 0; i < 6; ++i) std::printf("%.6f ", tau[i]); std::printf("\n");
    std::printf("M =\n"); for (int i = 0; i < 6; ++i) { for (int j = 0; j < 6; ++j) std::printf("%10.6f ", data.M(i, j)); std::printf("\n"); }
    Eigen::VectorXd g = computeGeneralizedGravity(model, data, q);
    std::printf("g = "); for (int i = 0; i < 6; ++i) std::printf("%.6f ", g[i]); std::printf("\n");
    const Eigen::VectorXd &qdd = aba(model, data, q, v, tau);
    std::printf("aba(tau) = "); for (int i = 0; i < 6; ++i) std::printf("%.12f ", qdd[i]); std::printf("\n");
    nonLinearEffects(model, data, q, v);
    y = tau - data.nle;
    crba(model, data, q);
    cholesky::decompose(model, data);
    cholesky::solve(model, data, y);
    std::printf("chol(tau) = "); for (int i = 0; i < 6; ++i) std::printf("%.12f ", y[i]); std::printf("\n");
    return 0;
  }
  if (!std::strcmp(what, "dump")) {
    // same LCG as dynprof dump: print M (full, symmetric) as hex bits for comparison
    uint64_t u = 12345;
    auto r = [&]() {
      u = u * 6364136223846793005ULL + 1442695040888963407ULL;
      return ((double)(u >> 11) / (double)(1ULL << 53)) * 6.0 - 3.0;
    };
    for (long k = 0; k < iters; ++k) {
      for (int i = 0; i < 6; ++i) q[i] = r();
      for (int i = 0; i < 6; ++i) v[i] = r();
      for (int i = 0; i < 6; ++i) a[i] = r();
      crba(model, data, q);
      data.M.triangularView<Eigen::StrictlyLower>() = data.M.transpose().triangularView<Eigen::StrictlyLower>();
      for (int i = 0; i < 6; ++i) for (int j = 0; j < 6; ++j) std::printf("%.17g ", data.M(i, j));
      std::printf("\n");
    }
    return 0;
  }

  double acc = 0.0;
  auto t0 = std::chrono::steady_clock::now();
  if (!std::strcmp(what, "rnea")) {
    for (long k = 0; k < iters; ++k) {
      clobber(q.data()); clobber(v.data()); clobber(a.data());
      acc += rnea(model, data, Q, V, A)[5];
    }
  } else if (!std::strcmp(what, "nle")) {
    for (long k = 0; k < iters; ++k) {
      clobber(q.data()); clobber(v.data());
      acc += nonLinearEffects(model, data, Q, V)[5];
    }
  } else if (!std::strcmp(what, "crba")) {  // default: LOCAL convention, upper triangle only
    for (long k = 0; k < iters; ++k) {
      clobber(q.data());
      acc += crba(model, data, Q)(0, 5);
    }
  } else if (!std::strcmp(what, "crba_world")) {
    for (long k = 0; k < iters; ++k) {
      clobber(q.data());
      acc += crba(model, data, Q, Convention::WORLD)(0, 5);
    }
  } else if (!std::strcmp(what, "crba_sym")) {  // + symmetric copy of the strict upper part
    for (long k = 0; k < iters; ++k) {
      clobber(q.data());
      crba(model, data, Q);
      data.M.triangularView<Eigen::StrictlyLower>() = data.M.transpose().triangularView<Eigen::StrictlyLower>();
      acc += data.M(5, 0);
    }
  } else if (!std::strcmp(what, "aba")) {  // default: LOCAL convention
    for (long k = 0; k < iters; ++k) {
      clobber(q.data()); clobber(v.data()); clobber(tau.data());
      acc += aba(model, data, Q, V, TAU)[5];
    }
  } else if (!std::strcmp(what, "aba_world")) {
    for (long k = 0; k < iters; ++k) {
      clobber(q.data()); clobber(v.data()); clobber(tau.data());
      acc += aba(model, data, Q, V, TAU, Convention::WORLD)[5];
    }
  } else if (!std::strcmp(what, "fdchol")) {  // nle + crba + cholesky::decompose + solve
    for (long k = 0; k < iters; ++k) {
      clobber(q.data()); clobber(v.data()); clobber(tau.data());
      nonLinearEffects(model, data, Q, V);
      crba(model, data, Q);
      cholesky::decompose(model, data);
      y = tau - data.nle;
      cholesky::solve(model, data, y);
      acc += y[5];
    }
  } else if (!std::strcmp(what, "fdchol_world")) {  // same with crba WORLD convention
    for (long k = 0; k < iters; ++k) {
      clobber(q.data()); clobber(v.data()); clobber(tau.data());
      nonLinearEffects(model, data, Q, V);
      crba(model, data, Q, Convention::WORLD);
      cholesky::decompose(model, data);
      y = tau - data.nle;
      cholesky::solve(model, data, y);
      acc += y[5];
    }
  } else {
    std::fprintf(stderr, "unknown %s\n", what);
    return 2;
  }
  auto t1 = std::chrono::steady_clock::now();
  sink = acc;
  double ns = std::chrono::duration<double, std::nano>(t1 - t0).count();
  std::printf("%s: %.1f ns/iter\n", what, ns / (double)(iters > 0 ? iters : 1));
  return 0;
}
