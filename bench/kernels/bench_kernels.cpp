// Benchmarks of the element kernels (Google Benchmark). Each benchmark iterates over a
// precomputed array of 1024 random generic stencils, one stencil per iteration, so that nothing
// can be hoisted; items/s is stencils per second. Benchmarks measure, they never pass or fail.
#include <benchmark/benchmark.h>

#include <vector>

#include <Eigen/Core>
// (Eigen/Core must come first)
#include <unsupported/Eigen/AutoDiff>

#include "../../tests/kernels/kernel_reference.hpp"
#include "thinshell/kernels/hinge_angle.hpp"
#include "thinshell/kernels/hinge_energy.hpp"
#include "thinshell/kernels/membrane.hpp"
#include "thinshell/kernels/pressure.hpp"

namespace tsk = thinshell::kernels;
using tk::Jet2;
using tsk::Mat12;
using tsk::Mat9;
using tsk::Vec12;
using tsk::Vec9;

namespace {

constexpr int kCount = 1024;
// Flops counted by hand from the kernels (see the comments in hinge_angle.hpp and membrane.hpp).
constexpr double kFlopsTheta = 56, kFlopsGrad = 135, kFlopsHess = 670, kFlopsStVK = 580;

const std::vector<Vec12> &hinges() {
  static const std::vector<Vec12> h = [] {
    std::mt19937_64 rng(123);
    std::vector<Vec12> v(kCount);
    for (auto &x : v)
      x = tk::random_hinge(rng, tk::Category::Generic, false).x;
    return v;
  }();
  return h;
}

struct Tri {
  tsk::MembraneRest r;
  Vec9 u;
};
const std::vector<Tri> &triangles() {
  static const std::vector<Tri> t = [] {
    std::mt19937_64 rng(321);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    std::vector<Tri> v(kCount);
    for (auto &tr : v) {
      Vec9 X;
      X << 0, 0, 0, 1, 0, 0, 0.5 + 0.5 * U(rng), 0.8 + 0.3 * U(rng), 0;
      for (int i = 0; i < 9; ++i)
        X[i] += 0.05 * U(rng);
      tr.r = tsk::membrane_rest(X);
      for (int i = 0; i < 9; ++i)
        tr.u[i] = 0.05 * U(rng);
    }
    return v;
  }();
  return t;
}

void set_counters(benchmark::State &state, double flops) {
  state.SetItemsProcessed(state.iterations());
  if (flops > 0)
    state.counters["FLOP/s"] =
        benchmark::Counter(flops * double(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_HingeAngle(benchmark::State &state) {
  const auto &h = hinges();
  size_t i = 0;
  for (auto _ : state) {
    double t = tsk::hinge_angle(h[i], nullptr, nullptr);
    benchmark::DoNotOptimize(t);
    i = (i + 1) & (kCount - 1);
  }
  set_counters(state, kFlopsTheta);
}

void BM_HingeGradient(benchmark::State &state) {
  const auto &h = hinges();
  size_t i = 0;
  Vec12 g;
  for (auto _ : state) {
    double t = tsk::hinge_angle(h[i], &g, nullptr);
    benchmark::DoNotOptimize(t);
    benchmark::DoNotOptimize(g.data());
    benchmark::ClobberMemory();
    i = (i + 1) & (kCount - 1);
  }
  set_counters(state, kFlopsGrad);
}

void BM_HingeHessian_ClosedForm(benchmark::State &state) {
  const auto &h = hinges();
  size_t i = 0;
  Vec12 g;
  Mat12 H;
  for (auto _ : state) {
    double t = tsk::hinge_angle(h[i], &g, &H);
    benchmark::DoNotOptimize(t);
    benchmark::DoNotOptimize(g.data());
    benchmark::DoNotOptimize(H.data());
    benchmark::ClobberMemory();
    i = (i + 1) & (kCount - 1);
  }
  set_counters(state, kFlopsHess);
}

// Dense second-order forward mode (value, 12-gradient, 12x12 Hessian through every operation)
// of the same angle, theta = atan2(-l0 det[x1-x0, x2-x0, x3-x0], N . N~).
void BM_HingeHessian_AutoDiff(benchmark::State &state) {
  const auto &h = hinges();
  size_t i = 0;
  Vec12 g;
  Mat12 H;
  std::array<Jet2<12>, 12> xj;
  for (auto _ : state) {
    for (int k = 0; k < 12; ++k)
      xj[k] = Jet2<12>::variable(h[i][k], k);
    const Jet2<12> t = tk::ref_theta(xj.data());
    g = t.g;
    H = t.H;
    benchmark::DoNotOptimize(t.v);
    benchmark::DoNotOptimize(g.data());
    benchmark::DoNotOptimize(H.data());
    benchmark::ClobberMemory();
    i = (i + 1) & (kCount - 1);
  }
  set_counters(state, 0);
}

// The same with Eigen's AutoDiffScalar nested (forward over forward).
void BM_HingeHessian_EigenAutoDiff(benchmark::State &state) {
  using Inner = Eigen::AutoDiffScalar<Eigen::Matrix<double, 12, 1>>;
  using Outer = Eigen::AutoDiffScalar<Eigen::Matrix<Inner, 12, 1>>;
  const auto &h = hinges();
  size_t i = 0;
  Vec12 g;
  Mat12 H;
  std::array<Outer, 12> xa;
  for (auto _ : state) {
    for (int k = 0; k < 12; ++k) {
      xa[k].value() = Inner(h[i][k], 12, k);
      xa[k].derivatives().setZero();
      xa[k].derivatives()[k] = Inner(1.0);
      for (int j = 0; j < 12; ++j)
        xa[k].derivatives()[j].derivatives().setZero();
    }
    const Outer t = tk::ref_theta(xa.data());
    for (int k = 0; k < 12; ++k) {
      g[k] = t.derivatives()[k].value();
      H.col(k) = t.derivatives()[k].derivatives();
    }
    benchmark::DoNotOptimize(g.data());
    benchmark::DoNotOptimize(H.data());
    benchmark::ClobberMemory();
    i = (i + 1) & (kCount - 1);
  }
  set_counters(state, 0);
}

// Central differences of the closed-form gradient (24 gradients per Hessian).
void BM_HingeHessian_FiniteDiff(benchmark::State &state) {
  const auto &h = hinges();
  size_t i = 0;
  Vec12 g, gp, gm;
  Mat12 H;
  for (auto _ : state) {
    const double t = tsk::hinge_angle(h[i], &g, nullptr);
    const double step = 1e-6;
    for (int k = 0; k < 12; ++k) {
      Vec12 x = h[i];
      x[k] += step;
      tsk::hinge_angle(x, &gp, nullptr);
      x[k] -= 2 * step;
      tsk::hinge_angle(x, &gm, nullptr);
      H.col(k) = (gp - gm) / (2 * step);
    }
    benchmark::DoNotOptimize(t);
    benchmark::DoNotOptimize(g.data());
    benchmark::DoNotOptimize(H.data());
    benchmark::ClobberMemory();
    i = (i + 1) & (kCount - 1);
  }
  set_counters(state, 0);
}

void BM_HingeBending(benchmark::State &state) {
  const auto &h = hinges();
  size_t i = 0;
  Vec12 g;
  Mat12 H;
  for (auto _ : state) {
    double e = tsk::hinge_bending(tsk::HingeEnergy::Shells, h[i], 0.1, 2.0, &g, &H);
    benchmark::DoNotOptimize(e);
    benchmark::DoNotOptimize(g.data());
    benchmark::DoNotOptimize(H.data());
    benchmark::ClobberMemory();
    i = (i + 1) & (kCount - 1);
  }
  set_counters(state, kFlopsHess + 12 + 2 * 144 + 20);
}

template <bool Linear> void BM_Membrane(benchmark::State &state) {
  const auto &t = triangles();
  size_t i = 0;
  Vec9 g;
  Mat9 H;
  for (auto _ : state) {
    double e = Linear ? tsk::membrane_linear(t[i].r, t[i].u, 1e9, 0.3, 1e-3, &g, &H)
                      : tsk::membrane_stvk(t[i].r, t[i].u, 1e9, 0.3, 1e-3, &g, &H);
    benchmark::DoNotOptimize(e);
    benchmark::DoNotOptimize(g.data());
    benchmark::DoNotOptimize(H.data());
    benchmark::ClobberMemory();
    i = (i + 1) & (kCount - 1);
  }
  set_counters(state, Linear ? 0 : kFlopsStVK);
}
void BM_Membrane_StVK(benchmark::State &state) {
  BM_Membrane<false>(state);
}
void BM_Membrane_Linear(benchmark::State &state) {
  BM_Membrane<true>(state);
}

void BM_Pressure(benchmark::State &state) {
  const auto &t = triangles();
  size_t i = 0;
  Vec9 f;
  Mat9 K;
  for (auto _ : state) {
    Vec9 x;
    x << t[i].u; // any 9 coordinates
    tsk::pressure_force(x, 1.5, &f, &K);
    benchmark::DoNotOptimize(f.data());
    benchmark::DoNotOptimize(K.data());
    benchmark::ClobberMemory();
    i = (i + 1) & (kCount - 1);
  }
  set_counters(state, 0);
}

} // namespace

BENCHMARK(BM_HingeAngle);
BENCHMARK(BM_HingeGradient);
BENCHMARK(BM_HingeHessian_ClosedForm);
BENCHMARK(BM_HingeHessian_AutoDiff);
BENCHMARK(BM_HingeHessian_EigenAutoDiff);
BENCHMARK(BM_HingeHessian_FiniteDiff);
BENCHMARK(BM_HingeBending);
BENCHMARK(BM_Membrane_StVK);
BENCHMARK(BM_Membrane_Linear);
BENCHMARK(BM_Pressure);
