// FK and Jacobians (space, body) for the Panda (config/panda.yaml, flange), and the same on
// Orocos KDL in the same run, with the ratio KDL/helix printed at the end.
//
// helix is timed twice: the production functions (fk, jacobian_space, jacobian_body: the
// factored chain with a batched sin/cos) and the seed's PoE recursions written out
// (fk_space_poe, fk_body_poe, jacobian_space_poe, jacobian_body_poe), which the tests use as
// the reference.
//
// KDL runs on two chains built from the same screw axes (tools/bench/kdl_chain.hpp): the "z"
// chain (RotZ joints between fixed frames, KDL's usual and fastest form) and the "screw" chain
// (RotAxis joints, the literal PoE). At start-up both are checked against helix: pose equal to
// 1e-12, and KDL's Jacobian (rows [v; omega], reference point at the tool, base frame) equal to
// helix's J_s after reordering and moving the reference point to the base origin, and to J_b
// after Ad(T^-1). KDL has no body-form FK or body Jacobian; its one FK and one Jacobian are the
// comparison for both helix forms. Configurations cycle through 1024 random ones inside the
// limits (KDL's RotAxis joint caches its pose for a repeated q, which a fixed q would reward).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "helix/kinematics/forward_kinematics.hpp"
#include "helix/kinematics/jacobian.hpp"
#include "helix/model/model_source.hpp"
#include "kdl_chain.hpp"

namespace {

using namespace helix;
constexpr int kN = 7;
constexpr size_t kConfigurations = 1024;

struct Fixture {
  ArmModel<kN> model;
  std::vector<JointVector<kN>> q;
  std::vector<KDL::JntArray> q_kdl;
  KDL::Chain z_chain;
  KDL::Chain screw_chain;
};

const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture out;
    out.model = make_arm_model<kN>(config::load_model({.file = HELIX_DEFAULT_CONFIG}), "flange");
    std::mt19937_64 rng(20261212);
    for (size_t k = 0; k < kConfigurations; ++k) {
      JointVector<kN> q;
      for (int i = 0; i < kN; ++i) {
        q(i) = std::uniform_real_distribution<double>(out.model.q_min_rad(i), out.model.q_max_rad(i))(rng);
      }
      out.q.push_back(q);
      out.q_kdl.push_back(bench::to_kdl<kN>(q));
    }
    out.z_chain = bench::make_z_chain(out.model);
    out.screw_chain = bench::make_screw_chain(out.model);
    return out;
  }();
  return f;
}

// Both KDL chains must compute what helix computes, or the ratios mean nothing.
bool verify_kdl(const Fixture& f) {
  double worst_pose = 0.0;
  double worst_jacobian = 0.0;
  for (const KDL::Chain* chain : {&f.z_chain, &f.screw_chain}) {
    KDL::ChainFkSolverPos_recursive kdl_fk(*chain);
    KDL::ChainJntToJacSolver jac(*chain);
    KDL::Frame F;
    KDL::Jacobian J(kN);
    for (size_t k = 0; k < 100; ++k) {
      kdl_fk.JntToCart(f.q_kdl[k], F);
      jac.JntToJac(f.q_kdl[k], J);
      const Mat4 T = fk_space_poe(f.model, f.q[k]);
      for (const Mat4& T_helix : {T, fk_body_poe(f.model, f.q[k]), fk(f.model, f.q[k])}) {
        worst_pose = std::max(worst_pose, (bench::from_kdl(F) - T_helix).cwiseAbs().maxCoeff());
      }
      const Jacobian<kN> J_s = bench::to_space_jacobian<kN>(J, T.topRightCorner<3, 1>());
      const Jacobian<kN> J_b = adjoint(inverse_transform(T)) * J_s;
      for (const Jacobian<kN>& J_helix : {jacobian_space(f.model, f.q[k]), jacobian_space_poe(f.model, f.q[k])}) {
        worst_jacobian = std::max(worst_jacobian, (J_s - J_helix).cwiseAbs().maxCoeff());
      }
      for (const Jacobian<kN>& J_helix : {jacobian_body(f.model, f.q[k]), jacobian_body_poe(f.model, f.q[k])}) {
        worst_jacobian = std::max(worst_jacobian, (J_b - J_helix).cwiseAbs().maxCoeff());
      }
    }
  }
  std::printf("KDL vs helix on 100 configurations, both chains: max |T diff| %.2e, max |J diff| %.2e\n",
              worst_pose, worst_jacobian);
  return worst_pose <= 1e-12 && worst_jacobian <= 1e-12;
}

// Every helix function here has the signature f(model, q) -> result.
template <auto function>
void helix_call(benchmark::State& state) {
  const Fixture& f = fixture();
  size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(function(f.model, f.q[k]));
    k = (k + 1) % kConfigurations;
  }
}
void BM_helix_fk(benchmark::State& state) { helix_call<fk<kN>>(state); }
void BM_helix_fk_space_poe(benchmark::State& state) { helix_call<fk_space_poe<kN>>(state); }
void BM_helix_fk_body_poe(benchmark::State& state) { helix_call<fk_body_poe<kN>>(state); }
void BM_helix_jacobian_space(benchmark::State& state) { helix_call<jacobian_space<kN>>(state); }
void BM_helix_jacobian_body(benchmark::State& state) { helix_call<jacobian_body<kN>>(state); }
void BM_helix_jacobian_space_poe(benchmark::State& state) { helix_call<jacobian_space_poe<kN>>(state); }
void BM_helix_jacobian_body_poe(benchmark::State& state) { helix_call<jacobian_body_poe<kN>>(state); }

void kdl_fk(benchmark::State& state, const KDL::Chain& chain) {
  const Fixture& f = fixture();
  KDL::ChainFkSolverPos_recursive kdl_fk(chain);
  KDL::Frame F;
  size_t k = 0;
  for (auto _ : state) {
    kdl_fk.JntToCart(f.q_kdl[k], F);
    benchmark::DoNotOptimize(F);
    k = (k + 1) % kConfigurations;
  }
}
void kdl_jacobian(benchmark::State& state, const KDL::Chain& chain) {
  const Fixture& f = fixture();
  KDL::ChainJntToJacSolver jac(chain);
  KDL::Jacobian J(kN);
  size_t k = 0;
  for (auto _ : state) {
    jac.JntToJac(f.q_kdl[k], J);
    benchmark::DoNotOptimize(J.data.data());
    benchmark::ClobberMemory();
    k = (k + 1) % kConfigurations;
  }
}
void BM_kdl_fk_z_chain(benchmark::State& state) { kdl_fk(state, fixture().z_chain); }
void BM_kdl_fk_screw_chain(benchmark::State& state) { kdl_fk(state, fixture().screw_chain); }
void BM_kdl_jacobian_z_chain(benchmark::State& state) { kdl_jacobian(state, fixture().z_chain); }
void BM_kdl_jacobian_screw_chain(benchmark::State& state) { kdl_jacobian(state, fixture().screw_chain); }

BENCHMARK(BM_helix_fk);
BENCHMARK(BM_helix_fk_space_poe);
BENCHMARK(BM_helix_fk_body_poe);
BENCHMARK(BM_helix_jacobian_space);
BENCHMARK(BM_helix_jacobian_body);
BENCHMARK(BM_helix_jacobian_space_poe);
BENCHMARK(BM_helix_jacobian_body_poe);
BENCHMARK(BM_kdl_fk_z_chain);
BENCHMARK(BM_kdl_fk_screw_chain);
BENCHMARK(BM_kdl_jacobian_z_chain);
BENCHMARK(BM_kdl_jacobian_screw_chain);

// Console output as usual, plus the CPU time per iteration of every run for the summary.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.run_type == Run::RT_Iteration) ns_[run.benchmark_name()] = run.GetAdjustedCPUTime();
    }
    ConsoleReporter::ReportRuns(runs);
  }
  void print_ratios() const {
    std::printf("\nKDL / helix (CPU time per call; goal FK >= 4x, Jacobian >= 5x):\n");
    std::printf("| operation | helix ns | KDL z-chain ns | ratio | KDL screw-chain ns | ratio |\n");
    std::printf("|---|---:|---:|---:|---:|---:|\n");
    row("FK (fk)", "BM_helix_fk", "BM_kdl_fk_z_chain", "BM_kdl_fk_screw_chain");
    row("Jacobian space", "BM_helix_jacobian_space", "BM_kdl_jacobian_z_chain", "BM_kdl_jacobian_screw_chain");
    row("Jacobian body", "BM_helix_jacobian_body", "BM_kdl_jacobian_z_chain", "BM_kdl_jacobian_screw_chain");
    row("FK space, PoE written out", "BM_helix_fk_space_poe", "BM_kdl_fk_z_chain", "BM_kdl_fk_screw_chain");
    row("FK body, PoE written out", "BM_helix_fk_body_poe", "BM_kdl_fk_z_chain", "BM_kdl_fk_screw_chain");
    row("Jacobian space, PoE recursion", "BM_helix_jacobian_space_poe", "BM_kdl_jacobian_z_chain",
        "BM_kdl_jacobian_screw_chain");
    row("Jacobian body, PoE recursion", "BM_helix_jacobian_body_poe", "BM_kdl_jacobian_z_chain",
        "BM_kdl_jacobian_screw_chain");
  }

 private:
  void row(const char* what, const std::string& helix, const std::string& kdl_z, const std::string& kdl_screw) const {
    const auto h = ns_.find(helix);
    const auto z = ns_.find(kdl_z);
    const auto s = ns_.find(kdl_screw);
    if (h == ns_.end() || z == ns_.end() || s == ns_.end()) return;  // filtered out
    std::printf("| %s | %.1f | %.1f | %.2fx | %.1f | %.2fx |\n", what, h->second, z->second, z->second / h->second,
                s->second, s->second / h->second);
  }
  std::map<std::string, double> ns_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  if (!verify_kdl(fixture())) {
    std::fprintf(stderr, "bench_kinematics: the KDL chains do not reproduce helix's kinematics\n");
    return 1;
  }
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.print_ratios();
  benchmark::Shutdown();
  return 0;
}
