// Benchmarks of the mid-edge bending kernels (midedge.hpp): the averaged model (one triangle with
// its three flaps, 18 dofs) and the edge-director (morley) model (the same plus three edge
// angles, 21 dofs), per iteration over 1024 precomputed random stencils; items/s is triangles per
// second. Measures only, never passes or fails.
#include <benchmark/benchmark.h>

#include <array>
#include <random>
#include <vector>

#include "../../tests/kernels/kernel_reference.hpp"
#include "thinshell/kernels/laminate.hpp"
#include "thinshell/kernels/membrane.hpp"
#include "thinshell/kernels/midedge_section.hpp"

namespace tsk = thinshell::kernels;

namespace {

constexpr int kMidedgeCount = 1024;
const std::array<tsk::EdgeKind, 3> kInterior = {tsk::EdgeKind::Interior, tsk::EdgeKind::Interior,
                                                tsk::EdgeKind::Interior};

struct MidedgeCase {
  tsk::Vec18 X; // rest stencil
  tsk::Vec18 x;
  tsk::MidedgeRest r;
  tsk::Vec3 phi; // edge angles for the morley model, up to +-0.3 rad
};

// Generic triangle (0,0,0), (1,0,0), (~0.5, ~0.9, 0) with flaps folded by up to +-1 rad; the rest
// stencil is the flat layout.
tsk::Vec18 midedge_stencil(std::mt19937_64 &rng, double amax) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const tsk::Vec3 q[3] = {tsk::Vec3(0, 0, 0), tsk::Vec3(1, 0, 0),
                          tsk::Vec3(0.5 + 0.3 * U(rng), 0.85 + 0.2 * U(rng), 0)};
  tsk::Vec18 x;
  for (int i = 0; i < 3; ++i)
    x.segment<3>(3 * i) = q[i];
  for (int i = 0; i < 3; ++i) {
    const tsk::Vec3 a = q[(i + 1) % 3], b = q[(i + 2) % 3];
    tsk::Vec3 w = tsk::Vec3(0, 0, 1).cross(b - a);
    if (w.dot(q[i] - a) > 0) w = -w;
    const double phi = amax * U(rng);
    x.segment<3>(9 + 3 * i) =
        0.5 * (a + b) + std::cos(phi) * w + std::sin(phi) * tsk::Vec3(0, 0, 1);
  }
  return x;
}

const std::vector<MidedgeCase> &midedge_cases() {
  static const std::vector<MidedgeCase> v = [] {
    std::mt19937_64 rng(777);
    std::vector<MidedgeCase> c(kMidedgeCount);
    for (auto &m : c) {
      m.X = midedge_stencil(rng, 0.0);
      m.r = tsk::midedge_rest(m.X, kInterior);
      m.x = midedge_stencil(rng, 1.0);
      std::uniform_real_distribution<double> U(-0.3, 0.3);
      m.phi = tsk::Vec3(U(rng), U(rng), U(rng));
    }
    return c;
  }();
  return v;
}

// kind: 0 energy, 1 + gradient, 2 + gradient + Hessian.
template <int kind> void BM_Midedge(benchmark::State &state) {
  const auto &c = midedge_cases();
  size_t i = 0;
  tsk::Vec18 g;
  tsk::Mat18 H;
  for (auto _ : state) {
    double W = tsk::midedge_bending(c[i].x, c[i].r, kInterior, 1e5, 0.3, 0.01,
                                    kind >= 1 ? &g : nullptr, kind >= 2 ? &H : nullptr);
    benchmark::DoNotOptimize(W);
    benchmark::DoNotOptimize(g.data());
    benchmark::DoNotOptimize(H.data());
    benchmark::ClobberMemory();
    i = (i + 1) & (kMidedgeCount - 1);
  }
  state.SetItemsProcessed(state.iterations());
}

constexpr std::array<double, 3> kSigns = {1.0, -1.0, 1.0};

template <int kind> void BM_Morley(benchmark::State &state) {
  const auto &c = midedge_cases();
  size_t i = 0;
  tsk::Vec21 g;
  tsk::Mat21 H;
  for (auto _ : state) {
    double W = tsk::morley_bending(c[i].x, c[i].phi, kSigns, c[i].r, kInterior, 1e5, 0.3, 0.01,
                                   kind >= 1 ? &g : nullptr, kind >= 2 ? &H : nullptr);
    benchmark::DoNotOptimize(W);
    benchmark::DoNotOptimize(g.data());
    benchmark::DoNotOptimize(H.data());
    benchmark::ClobberMemory();
    i = (i + 1) & (kMidedgeCount - 1);
  }
  state.SetItemsProcessed(state.iterations());
}

// The sections: the angle-ply of tests/sections (E1/E2 = 25), and an unsymmetric [0/90] of it
// heated through its thickness.
tsk::BendingSection bench_section(bool coupled) {
  tsk::PlyMaterial ud;
  ud.E1 = 25e3;
  ud.E2 = 1e3;
  ud.G12 = 0.5e3;
  ud.nu12 = 0.25;
  ud.alpha1 = 1e-5;
  ud.alpha2 = 2e-5;
  const double d = M_PI / 180;
  std::vector<tsk::Ply> plies;
  if (coupled)
    plies = {{ud, 0.005, 0.0}, {ud, 0.005, 90 * d}};
  else
    plies = {
        {ud, 0.0025, 45 * d}, {ud, 0.0025, -45 * d}, {ud, 0.0025, -45 * d}, {ud, 0.0025, 45 * d}};
  const tsk::SectionStiffness st = tsk::laminate_stiffness(plies);
  tsk::BendingSection b;
  b.D = st.D;
  b.B = st.B;
  b.M0 = coupled ? tsk::Vec3(st.MTg) : tsk::Vec3(tsk::Vec3::Zero());
  b.coupled = st.coupled();
  return b;
}

template <int kind, bool coupled> void BM_MorleySection(benchmark::State &state) {
  const auto &c = midedge_cases();
  static const tsk::BendingSection sec = bench_section(coupled);
  std::vector<tsk::MembraneRest> frames;
  std::vector<tsk::Vec9> u9;
  for (const auto &m : c) {
    frames.push_back(tsk::membrane_rest(tsk::Vec9(m.X.head<9>())));
    u9.push_back(m.x.head<9>() - m.X.head<9>());
  }
  size_t i = 0;
  tsk::Vec21 g;
  tsk::Mat21 H;
  for (auto _ : state) {
    double W = tsk::midedge_bending_section<21>(c[i].x, c[i].phi, kSigns, c[i].r, frames[i], u9[i],
                                                kInterior, sec, kind >= 1 ? &g : nullptr,
                                                kind >= 2 ? &H : nullptr);
    benchmark::DoNotOptimize(W);
    benchmark::DoNotOptimize(g.data());
    benchmark::DoNotOptimize(H.data());
    benchmark::ClobberMemory();
    i = (i + 1) & (kMidedgeCount - 1);
  }
  state.SetItemsProcessed(state.iterations());
}

} // namespace

BENCHMARK(BM_Midedge<0>)->Name("BM_Midedge_Energy");
BENCHMARK(BM_Midedge<1>)->Name("BM_Midedge_Gradient");
BENCHMARK(BM_Midedge<2>)->Name("BM_Midedge_Hessian");
BENCHMARK(BM_Morley<0>)->Name("BM_Morley_Energy");
BENCHMARK(BM_Morley<1>)->Name("BM_Morley_Gradient");
BENCHMARK(BM_Morley<2>)->Name("BM_Morley_Hessian");
BENCHMARK(BM_MorleySection<0, false>)->Name("BM_MorleyLaminate_Energy");
BENCHMARK(BM_MorleySection<1, false>)->Name("BM_MorleyLaminate_Gradient");
BENCHMARK(BM_MorleySection<2, false>)->Name("BM_MorleyLaminate_Hessian");
BENCHMARK(BM_MorleySection<0, true>)->Name("BM_MorleyCoupled_Energy");
BENCHMARK(BM_MorleySection<1, true>)->Name("BM_MorleyCoupled_Gradient");
BENCHMARK(BM_MorleySection<2, true>)->Name("BM_MorleyCoupled_Hessian");
