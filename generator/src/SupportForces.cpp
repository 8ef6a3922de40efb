// Lawson–Hanson NNLS on 3-vectors: min |ẑ − N f| subject to f >= 0.
#include "arches/generator/SupportForces.h"

#include <algorithm>
#include <Eigen/Dense>

namespace arches::generator {

namespace {

// Least-squares solution on the columns in `set` (minimum norm if they are dependent).
Eigen::VectorXd solveOnSet(std::span<const Vec3> normals, const std::vector<int>& set, int* rank) {
  Eigen::Matrix<double, 3, Eigen::Dynamic> a(3, static_cast<Eigen::Index>(set.size()));
  for (std::size_t k = 0; k < set.size(); ++k) a.col(static_cast<Eigen::Index>(k)) = normals[static_cast<std::size_t>(set[k])];
  Eigen::CompleteOrthogonalDecomposition<Eigen::Matrix<double, 3, Eigen::Dynamic>> cod(a);
  // Normals are unit vectors, so a relative threshold on the pivots is scale-free.
  cod.setThreshold(1e-12);
  if (rank) *rank = static_cast<int>(cod.rank());
  return cod.solve(Vec3::UnitZ());
}

}  // namespace

SupportForces solveSupportForces(std::span<const Vec3> normals) {
  const std::size_t n = normals.size();
  SupportForces out;
  out.force.assign(n, 0.0);
  std::vector<int> set;
  // in_set: 1 in the passive set; banned: entered and left again at once, a rounding-level
  // gradient that would otherwise be re-added forever.
  std::vector<char> in_set(n, 0), banned(n, 0);
  const Vec3 z = Vec3::UnitZ();
  for (std::size_t outer = 0; outer < 4 * n + 8; ++outer) {
    Vec3 residual = z;
    for (std::size_t i = 0; i < n; ++i) residual -= out.force[i] * normals[i];
    int best = -1;
    double best_w = kForceTolerance;
    for (std::size_t i = 0; i < n; ++i) {
      if (in_set[i] || banned[i]) continue;
      const double w = normals[i].dot(residual);
      if (w > best_w) best_w = w, best = static_cast<int>(i);
    }
    if (best < 0) break;
    set.push_back(best);
    in_set[static_cast<std::size_t>(best)] = 1;
    for (std::size_t inner = 0; inner < 4 * n + 8; ++inner) {
      const Eigen::VectorXd s = solveOnSet(normals, set, nullptr);
      if (s.size() == 0 || s.minCoeff() > 0) {
        for (std::size_t k = 0; k < set.size(); ++k) out.force[static_cast<std::size_t>(set[k])] = s[static_cast<Eigen::Index>(k)];
        break;
      }
      // Step from the current feasible point toward s until the first force reaches zero.
      double alpha = 1.0;
      std::size_t blocking = 0;
      for (std::size_t k = 0; k < set.size(); ++k) {
        const double sk = s[static_cast<Eigen::Index>(k)];
        const double fk = out.force[static_cast<std::size_t>(set[k])];
        if (sk <= 0 && fk - sk > 0 && fk / (fk - sk) < alpha) alpha = fk / (fk - sk), blocking = k;
        if (sk <= 0 && !(fk - sk > 0)) alpha = 0, blocking = k;
      }
      std::vector<int> kept;
      for (std::size_t k = 0; k < set.size(); ++k) {
        const auto i = static_cast<std::size_t>(set[k]);
        double& fk = out.force[i];
        fk += alpha * (s[static_cast<Eigen::Index>(k)] - fk);
        if (k == blocking || fk <= 0) {
          fk = 0.0;
          in_set[i] = 0;
          if (set[k] == best && inner == 0) banned[i] = 1;
        } else {
          kept.push_back(set[k]);
        }
      }
      set.swap(kept);
      if (set.empty()) break;
    }
  }
  Vec3 residual = z;
  for (std::size_t i = 0; i < n; ++i) {
    if (out.force[i] > kForceTolerance) out.active.push_back(static_cast<int>(i));
    else out.force[i] = 0.0;
    residual -= out.force[i] * normals[i];
  }
  if (!out.active.empty()) solveOnSet(normals, out.active, &out.rank);
  out.descent = -residual;
  return out;
}

bool carriesWeight(const SupportForces& forces) {
  if (forces.active.empty()) return false;
  // The residual is dimensionless (weight = 1); at a true balance it is rounding noise, which
  // grows with the forces (near-horizontal supports carry forces far above the weight).
  double total = 0;
  for (double f : forces.force) total += f;
  if (forces.descent.norm() > 1e-10 * (1 + total)) return false;
  return forces.rank >= 3;
}

}  // namespace arches::generator
