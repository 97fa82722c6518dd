// The kinematics core is called from the control loop: it must not touch the heap.
#include <gtest/gtest.h>

#include <cstdlib>

#include "allocation_counter.hpp"
#include "helix/kinematics/forward_kinematics.hpp"
#include "helix/kinematics/jacobian.hpp"
#include "helix/kinematics/manipulability.hpp"
#include "helix/kinematics/singularity.hpp"
#include "panda_fixture.hpp"

namespace helix {
namespace {

TEST(KinematicsAllocation, GuardCountsAllocations) {
  // The guard itself must be able to fail.
  testing::AllocationGuard guard;
  std::vector<double> v(16, 1.0);
  asm volatile("" : : "r"(v.data()) : "memory");  // keep the allocation from being elided
  EXPECT_GE(guard.count(), 1);
  // malloc too (C libraries, and a sanitizer build's counting hook).
  void* p = std::malloc(48);
  asm volatile("" : : "r"(p) : "memory");
  std::free(p);
  EXPECT_GE(guard.count(), 2);
}

TEST(KinematicsAllocation, CoreAllocatesNothing) {
  const ArmModel<7>& model = test::panda();
  std::mt19937_64 rng(41);
  std::vector<test::Q7> qs;
  for (int i = 0; i < 200; ++i) qs.push_back(test::random_configuration(rng, model));
  double sink = 0.0;
  testing::AllocationGuard guard;
  for (const test::Q7& q : qs) {
    sink += fk_space_poe(model, q)(0, 3) + fk_body_poe(model, q)(1, 3) + fk(model, q)(2, 3);
    sink += jacobian_space_poe(model, q)(3, 1) + jacobian_body_poe(model, q)(4, 2);
    const Jacobian<7> J_s = jacobian_space(model, q);
    const Jacobian<7> J_b = jacobian_body(model, q);
    Mat4 T;
    Jacobian<7> J;
    fk_jacobian_space(model, q, T, J);
    fk_jacobian_body(model, q, T, J);
    const Manipulability m = manipulability(J_s);
    sink += m.full.volume + m.angular.isotropy + manipulability_volume(J_b);
    sink += analyze_singularity(J_s).rank;
    sink += log6(T)(0) + exp6(log6(T))(0, 0) + adjoint(T)(0, 0);
  }
  EXPECT_EQ(guard.count(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace helix
