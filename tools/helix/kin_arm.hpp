// `helix kin`'s work on a fixed-size arm: one function template per query, instantiated once
// per joint count (see with_arm_model in cli_common.hpp).
#pragma once

#include <cstdio>
#include <iostream>

#include "cli_common.hpp"
#include "helix/kinematics/forward_kinematics.hpp"
#include "helix/kinematics/jacobian.hpp"
#include "helix/kinematics/manipulability.hpp"
#include "helix/kinematics/singularity.hpp"

namespace helix::cli::kin {

enum class Query { kFk, kJacobian, kManip, kSingular };

struct KinOptions {
  ModelOptions model;
  std::string form = "space";
  bool degrees = false;
  bool batch = false;
  std::vector<double> q;
};

template <int N>
JointVector<N> to_joint_vector(const std::vector<double>& values) {
  JointVector<N> q;
  for (int i = 0; i < N; ++i) q(i) = values[static_cast<size_t>(i)];
  return q;
}

template <typename Matrix>
void print_matrix(const Matrix& M) {
  for (int r = 0; r < M.rows(); ++r) {
    for (int c = 0; c < M.cols(); ++c) std::printf("%s%13.8f", c ? " " : "", M(r, c) == 0.0 ? 0.0 : M(r, c));
    std::printf("\n");
  }
}

template <typename Matrix>
std::string row_major(const Matrix& M) {
  std::string out;
  for (int r = 0; r < M.rows(); ++r) {
    for (int c = 0; c < M.cols(); ++c) {
      if (!out.empty()) out += ' ';
      out += format_number(M(r, c));
    }
  }
  return out;
}

template <int N>
Jacobian<N> jacobian_in(const ArmModel<N>& model, const JointVector<N>& q, const std::string& form) {
  return form == "body" ? jacobian_body(model, q) : jacobian_space(model, q);
}

inline void print_number(const char* label, double value) {
  if (std::isinf(value)) {
    std::printf("  %-17s inf\n", label);
  } else {
    std::printf("  %-17s %.6g\n", label, value);
  }
}

template <int Rows>
void print_ellipsoid(const char* title, const Ellipsoid<Rows>& e, bool batch) {
  if (batch) {
    std::printf("%s %s %s ", format_number(e.isotropy).c_str(), format_number(e.condition_number).c_str(),
                format_number(e.volume).c_str());
    return;
  }
  std::printf("%s%s\n", title, e.singular ? " (singular)" : "");
  print_number("isotropy", e.isotropy);
  print_number("condition number", e.condition_number);
  print_number("volume", e.volume);
  std::printf("  principal axes (semi-axis length: unit direction), largest first:\n");
  for (int k = Rows - 1; k >= 0; --k) {
    std::printf("    %.6g:", e.semi_axis_lengths(k));
    for (int r = 0; r < Rows; ++r) std::printf(" %9.5f", e.axes(r, k) == 0.0 ? 0.0 : e.axes(r, k));
    std::printf("\n");
  }
}

template <int N>
void run_query(Query query, const KinOptions& o, const ArmModel<N>& model, const JointVector<N>& q) {
  switch (query) {
    case Query::kFk: {
      const Mat4 T = o.form == "body" ? fk_body_poe(model, q) : fk_space_poe(model, q);
      if (o.batch) {
        std::printf("%s\n", row_major(T).c_str());
      } else {
        std::printf("T_sb (%s form, tool %s):\n", o.form.c_str(), model.tool_name.c_str());
        print_matrix(T);
      }
      break;
    }
    case Query::kJacobian: {
      const Jacobian<N> J = jacobian_in(model, q, o.form);
      if (o.batch) {
        std::printf("%s\n", row_major(J).c_str());
      } else {
        std::printf("J_%c (rows omega_x omega_y omega_z v_x v_y v_z):\n", o.form == "body" ? 'b' : 's');
        print_matrix(J);
      }
      break;
    }
    case Query::kManip: {
      const Manipulability m = manipulability(jacobian_in(model, q, o.form));
      if (!o.batch) std::printf("manipulability of the %s Jacobian\n", o.form.c_str());
      print_ellipsoid("full 6xN:", m.full, o.batch);
      print_ellipsoid("angular 3xN (rows omega):", m.angular, o.batch);
      print_ellipsoid("linear 3xN (rows v):", m.linear, o.batch);
      if (o.batch) std::printf("\n");
      break;
    }
    case Query::kSingular: {
      const SingularityReport<N> s = analyze_singularity(jacobian_in(model, q, o.form));
      if (o.batch) {
        std::string dependent;
        for (int j = 0; j < N; ++j) {
          if (s.dependent[static_cast<size_t>(j)]) dependent += " q" + std::to_string(j + 1);
        }
        std::printf("%d%s\n", s.rank, dependent.c_str());
        break;
      }
      std::printf("rank %d (of %d; singular values below %.3g count as zero)\n", s.rank, N < 6 ? N : 6,
                  s.tolerance);
      std::printf("singular values:");
      for (int k = 0; k < s.singular_values.size(); ++k) std::printf(" %.6g", s.singular_values(k));
      std::printf("\n");
      int count = 0;
      for (int j = 0; j < N; ++j) count += s.dependent[static_cast<size_t>(j)] ? 1 : 0;
      std::printf("%d linearly dependent joints%s\n", count, count ? ":" : "");
      for (int j = 0; j < N; ++j) {
        if (!s.dependent[static_cast<size_t>(j)]) continue;
        std::printf("  q%d depends on:", j + 1);
        for (int k = 0; k < N; ++k) {
          if (s.depends_on[static_cast<size_t>(j)][static_cast<size_t>(k)]) std::printf(" q%d", k + 1);
        }
        std::printf("\n");
      }
      break;
    }
  }
}

// The configurations from the command line or from --batch lines, each answered by run_query.
template <int N>
void run_kin(Query query, const KinOptions& o, const ArmModel<N>& model) {
  if (o.batch) {
    if (!o.q.empty()) throw InputError("<command line>", 0, "q", "give joint values on stdin with --batch, not as arguments");
    for_each_batch_line(std::cin, N, "q", [&](int, const std::vector<double>& values) {
      run_query<N>(query, o, model, to_joint_vector<N>(values));
    });
  } else {
    run_query<N>(query, o, model, to_joint_vector<N>(joint_values(o.q, N, o.degrees, "q")));
  }
}

}  // namespace helix::cli::kin

// PREFIX `template`: the definition for N (a translation unit of its own per count, generated by
// tools/CMakeLists.txt); `extern template`: everywhere else.
#define HELIX_KIN_ARM(PREFIX, N) PREFIX void helix::cli::kin::run_kin<N>(helix::cli::kin::Query, const helix::cli::kin::KinOptions&, const helix::ArmModel<N>&);
HELIX_FOR_EACH_JOINT_COUNT(HELIX_KIN_ARM, extern template)
