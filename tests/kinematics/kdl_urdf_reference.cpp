// Compiled for generic x86-64 (tests/kinematics/CMakeLists.txt): no helix header here.
#include "kdl_urdf_reference.hpp"

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <stdexcept>

namespace helix::testing {
namespace {

KDL::Chain chain_from(const std::string& file, const std::string& base, const std::string& tip) {
  KDL::Tree tree;
  if (!kdl_parser::treeFromFile(file, tree)) throw std::runtime_error("kdl_parser refused " + file);
  KDL::Chain chain;
  if (!tree.getChain(base, tip, chain)) throw std::runtime_error("KDL has no chain " + base + " -> " + tip);
  return chain;
}

}  // namespace

struct KdlUrdfChain::Solvers {
  Solvers(const std::string& file, const std::string& base, const std::string& tip)
      : chain(chain_from(file, base, tip)), fk(chain), jac(chain) {}
  KDL::JntArray joints(std::span<const double> q) const {
    if (q.size() != chain.getNrOfJoints()) throw std::invalid_argument("KdlUrdfChain: wrong joint count");
    KDL::JntArray out(chain.getNrOfJoints());
    for (std::size_t i = 0; i < q.size(); ++i) out(static_cast<unsigned>(i)) = q[i];
    return out;
  }
  KDL::Chain chain;
  mutable KDL::ChainFkSolverPos_recursive fk;
  mutable KDL::ChainJntToJacSolver jac;
};

KdlUrdfChain::KdlUrdfChain(const std::string& file, const std::string& base_link, const std::string& tip_link)
    : solvers_(std::make_unique<Solvers>(file, base_link, tip_link)) {}

KdlUrdfChain::~KdlUrdfChain() = default;

std::size_t KdlUrdfChain::joint_count() const { return solvers_->chain.getNrOfJoints(); }

std::vector<std::string> KdlUrdfChain::joint_names() const {
  std::vector<std::string> out;
  for (const KDL::Segment& s : solvers_->chain.segments) {
    if (s.getJoint().getType() != KDL::Joint::None) out.push_back(s.getJoint().getName());
  }
  return out;
}

std::array<double, 16> KdlUrdfChain::fk(std::span<const double> q) const {
  KDL::Frame F;
  if (solvers_->fk.JntToCart(solvers_->joints(q), F) < 0) throw std::runtime_error("KDL FK failed");
  std::array<double, 16> T{};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T[static_cast<std::size_t>(4 * r + c)] = F.M(r, c);
    T[static_cast<std::size_t>(4 * r + 3)] = F.p(r);
  }
  T[15] = 1.0;
  return T;
}

std::vector<double> KdlUrdfChain::jacobian(std::span<const double> q) const {
  KDL::Jacobian J(static_cast<unsigned>(joint_count()));
  if (solvers_->jac.JntToJac(solvers_->joints(q), J) < 0) throw std::runtime_error("KDL Jacobian failed");
  std::vector<double> out(6 * joint_count());
  for (unsigned r = 0; r < 6; ++r) {
    for (unsigned c = 0; c < J.columns(); ++c) out[r * J.columns() + c] = J(r, c);
  }
  return out;
}

}  // namespace helix::testing
