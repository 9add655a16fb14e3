// The Cholesky factor L (L L^T = A) of a symmetric positive definite matrix that grows by one row
// and column at a time and loses its first (oldest) row and column, each in O(n^2) instead of the
// O(n^3) of factoring again: the kernel model's A = K + noise * I over its memory.
#pragma once

#include <cstddef>

#include <Eigen/Core>

namespace fido::rl::kernel {

class IncrementalCholesky {
 public:
  explicit IncrementalCholesky(std::size_t capacity = 0);

  std::size_t size() const { return size_; }
  std::size_t capacity() const { return capacity_; }
  // L's leading size() x size() block; only its lower triangle is meaningful.
  Eigen::Block<const Eigen::MatrixXd> factor() const {
    return lower_.topLeftCorner(static_cast<Eigen::Index>(size_), static_cast<Eigen::Index>(size_));
  }

  // Factors `a` (n x n, n <= capacity, only its lower triangle is read) from scratch. False when it
  // is not numerically positive definite; the factor is then empty.
  bool factor(const Eigen::Ref<const Eigen::MatrixXd>& a);
  // Appends a row and column: `column` holds A(i, n) for the i < n rows already in, `diagonal`
  // A(n, n). False, changing nothing, when the new pivot would not be positive (the caller factors
  // again with more jitter), or when the factor is full.
  bool append(const Eigen::Ref<const Eigen::VectorXd>& column, double diagonal);
  // Removes the first row and column: the factor of A's trailing block, by a rank-one update
  // (A22 = L22 L22^T + l21 l21^T).
  void remove_first();
  void clear() { size_ = 0; }

  // Solves L z = b in place (b has size() entries).
  void solve_lower(Eigen::Ref<Eigen::VectorXd> b) const;
  // Solves A x = b in place.
  void solve(Eigen::Ref<Eigen::VectorXd> b) const;
  // ln det A = 2 sum ln L(i, i).
  double log_determinant() const;

  // For persistence: the lower triangle, row by row (n (n + 1) / 2 values), and back. restore()
  // returns false for a size over the capacity or a non-positive or non-finite pivot.
  void lower_triangle(double* out) const;
  bool restore(std::size_t size, const double* lower_triangle);

 private:
  std::size_t capacity_ = 0;
  std::size_t size_ = 0;
  Eigen::MatrixXd lower_;          // capacity x capacity
  Eigen::VectorXd update_scratch_;  // capacity
};

}  // namespace fido::rl::kernel
