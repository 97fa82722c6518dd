// Compiled for generic x86-64 (tools/bench/CMakeLists.txt): it includes no helix header, so the
// only Eigen code it instantiates is the one KDL's headers need, built like libkdl's.
#include "kdl_ik_runner.hpp"

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>
#include <stdexcept>
#include <string>

namespace helix::bench {
namespace {

KDL::Frame to_kdl(const RowMajorPose& T) {
  return KDL::Frame(KDL::Rotation(T[0], T[1], T[2], T[4], T[5], T[6], T[8], T[9], T[10]),
                    KDL::Vector(T[3], T[7], T[11]));
}

// The same chain as kdl_chain.hpp's make_z_chain.
KDL::Chain make_z_chain(const std::vector<RowMajorPose>& frames) {
  if (frames.size() < 2) {
    throw std::invalid_argument("kdl_ik_runner: the z chain needs a base frame and a joint");
  }
  KDL::Chain chain;
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), to_kdl(frames[0])));
  for (std::size_t i = 1; i < frames.size(); ++i) {
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ), to_kdl(frames[i])));
  }
  return chain;
}

KDL::JntArray to_kdl(const std::vector<double>& q, std::size_t n, const char* what) {
  if (q.size() != n) {
    throw std::invalid_argument(std::string("kdl_ik_runner: ") + what + " has the wrong size");
  }
  KDL::JntArray out(static_cast<unsigned>(n));
  for (std::size_t i = 0; i < n; ++i) out(static_cast<unsigned>(i)) = q[i];
  return out;
}

}  // namespace

// Member order matters: the solvers keep references to the chain and to each other.
struct KdlIkRunner::Solvers {
  explicit Solvers(const KdlIkSettings& s)
      : chain(make_z_chain(s.z_chain_frames)),
        q_min(to_kdl(s.q_min_rad, chain.getNrOfJoints(), "q_min_rad")),
        q_max(to_kdl(s.q_max_rad, chain.getNrOfJoints(), "q_max_rad")),
        q_init(to_kdl(s.q_init_rad, chain.getNrOfJoints(), "q_init_rad")),
        q_out(chain.getNrOfJoints()),
        fk(chain),
        vel(chain),
        nr_jl(chain, q_min, q_max, fk, vel, s.nr_jl_max_iterations, s.nr_jl_eps),
        // Unit weights: LMA stops on the weighted error norm, and its default rotation weight
        // 0.1 would stop it at rotation errors up to 1e-4 rad, outside the success criterion.
        lma(chain, Eigen::Matrix<double, 6, 1>::Ones(), s.lma_eps, s.lma_max_iterations) {}

  KDL::Chain chain;
  KDL::JntArray q_min;
  KDL::JntArray q_max;
  KDL::JntArray q_init;
  KDL::JntArray q_out;
  KDL::ChainFkSolverPos_recursive fk;
  KDL::ChainIkSolverVel_pinv vel;
  KDL::ChainIkSolverPos_NR_JL nr_jl;
  KDL::ChainIkSolverPos_LMA lma;
};

KdlIkRunner::KdlIkRunner(const KdlIkSettings& settings) : solvers_(std::make_unique<Solvers>(settings)) {}

KdlIkRunner::~KdlIkRunner() = default;

std::size_t KdlIkRunner::joint_count() const { return solvers_->chain.getNrOfJoints(); }

RowMajorPose KdlIkRunner::fk(std::span<const double> q_rad) const {
  const std::size_t n = joint_count();
  if (q_rad.size() != n) throw std::invalid_argument("kdl_ik_runner: fk: q has the wrong size");
  KDL::JntArray q(static_cast<unsigned>(n));
  for (std::size_t i = 0; i < n; ++i) q(static_cast<unsigned>(i)) = q_rad[i];
  KDL::Frame F;
  solvers_->fk.JntToCart(q, F);
  RowMajorPose T{};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T[static_cast<std::size_t>(4 * r + c)] = F.M(r, c);
    T[static_cast<std::size_t>(4 * r + 3)] = F.p(r);
  }
  T[15] = 1.0;
  return T;
}

namespace {

// A short span would be written past its end: one compare per solve, after KDL's work.
void copy_out(const KDL::JntArray& q, std::span<double> q_out_rad) {
  const std::size_t n = q.rows();
  if (q_out_rad.size() != n) throw std::invalid_argument("kdl_ik_runner: q_out has the wrong size");
  for (std::size_t i = 0; i < n; ++i) q_out_rad[i] = q(static_cast<unsigned>(i));
}

}  // namespace

int KdlIkRunner::solve_nr_jl(const RowMajorPose& T_sd, std::span<double> q_out_rad) {
  const int status = solvers_->nr_jl.CartToJnt(solvers_->q_init, to_kdl(T_sd), solvers_->q_out);
  copy_out(solvers_->q_out, q_out_rad);
  return status;
}

int KdlIkRunner::solve_lma(const RowMajorPose& T_sd, std::span<double> q_out_rad) {
  const int status = solvers_->lma.CartToJnt(solvers_->q_init, to_kdl(T_sd), solvers_->q_out);
  copy_out(solvers_->q_out, q_out_rad);
  return status;
}

}  // namespace helix::bench
