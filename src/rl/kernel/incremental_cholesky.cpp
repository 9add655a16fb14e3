#include "rl/kernel/incremental_cholesky.h"

#include <cmath>

#include <Eigen/Cholesky>

namespace fido::rl::kernel {

using Eigen::Index;

IncrementalCholesky::IncrementalCholesky(std::size_t capacity)
    : capacity_(capacity),
      lower_(Eigen::MatrixXd::Zero(static_cast<Index>(capacity), static_cast<Index>(capacity))),
      update_scratch_(static_cast<Index>(capacity)) {}

bool IncrementalCholesky::factor(const Eigen::Ref<const Eigen::MatrixXd>& a) {
  const Index n = a.rows();
  size_ = 0;
  if (static_cast<std::size_t>(n) > capacity_ || a.cols() != n) return false;
  auto block = lower_.topLeftCorner(n, n);
  block.triangularView<Eigen::Lower>() = a;
  // In place, on the block of the preallocated storage: no allocation.
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(block);
  if (llt.info() != Eigen::Success) return false;
  for (Index i = 0; i < n; ++i) {
    if (!(block(i, i) > 0) || !std::isfinite(block(i, i))) return false;
  }
  size_ = static_cast<std::size_t>(n);
  return true;
}

bool IncrementalCholesky::append(const Eigen::Ref<const Eigen::VectorXd>& column, double diagonal) {
  if (size_ >= capacity_) return false;
  const auto n = static_cast<Index>(size_);
  // The new row r solves L r = column; the new pivot is sqrt(diagonal - r.r).
  auto row = update_scratch_.head(n);
  row = column.head(n);
  solve_lower(row);
  const double d = diagonal - row.squaredNorm();
  if (!(d > 1e-12 * std::abs(diagonal)) || !std::isfinite(d)) return false;
  lower_.row(n).head(n) = row.transpose();
  lower_(n, n) = std::sqrt(d);
  ++size_;
  return true;
}

void IncrementalCholesky::remove_first() {
  if (size_ == 0) return;
  const auto n = static_cast<Index>(size_);
  // Rank-one update of L22 with x = l21 (the first column below the diagonal).
  auto x = update_scratch_.head(n);
  x = lower_.col(0).head(n);
  for (Index k = 1; k < n; ++k) {
    const double lkk = lower_(k, k);
    const double r = std::sqrt(lkk * lkk + x(k) * x(k));
    const double c = r / lkk, s = x(k) / lkk;
    lower_(k, k) = r;
    for (Index i = k + 1; i < n; ++i) {
      lower_(i, k) = (lower_(i, k) + s * x(i)) / c;
      x(i) = c * x(i) - s * lower_(i, k);
    }
  }
  // Shift the trailing block up and left by one. Column j reads column j + 1, not yet written.
  for (Index j = 0; j + 1 < n; ++j) {
    for (Index i = j; i + 1 < n; ++i) lower_(i, j) = lower_(i + 1, j + 1);
  }
  --size_;
}

void IncrementalCholesky::solve_lower(Eigen::Ref<Eigen::VectorXd> b) const {
  // Column by column, so that L is read down its (contiguous) columns. Each b(i) still has the
  // terms L(i, k) b(k) subtracted in the order k = 0, 1, ... and is then divided by L(i, i): the
  // same operations, in the same order, as the row-by-row substitution.
  const auto n = static_cast<Index>(size_);
  for (Index j = 0; j < n; ++j) {
    const double bj = b(j) / lower_(j, j);
    b(j) = bj;
    const double* column = lower_.col(j).data();
    for (Index i = j + 1; i < n; ++i) b(i) -= column[i] * bj;
  }
}

void IncrementalCholesky::solve(Eigen::Ref<Eigen::VectorXd> b) const {
  solve_lower(b);
  const auto n = static_cast<Index>(size_);
  for (Index i = n - 1; i >= 0; --i) {
    double s = b(i);
    for (Index k = i + 1; k < n; ++k) s -= lower_(k, i) * b(k);
    b(i) = s / lower_(i, i);
  }
}

double IncrementalCholesky::log_determinant() const {
  double s = 0;
  for (Index i = 0; i < static_cast<Index>(size_); ++i) s += std::log(lower_(i, i));
  return 2 * s;
}

void IncrementalCholesky::lower_triangle(double* out) const {
  for (Index i = 0; i < static_cast<Index>(size_); ++i) {
    for (Index j = 0; j <= i; ++j) *out++ = lower_(i, j);
  }
}

bool IncrementalCholesky::restore(std::size_t size, const double* lower_triangle) {
  size_ = 0;
  if (size > capacity_) return false;
  for (Index i = 0; i < static_cast<Index>(size); ++i) {
    for (Index j = 0; j <= i; ++j) {
      const double v = *lower_triangle++;
      if (!std::isfinite(v) || (i == j && !(v > 0))) return false;
      lower_(i, j) = v;
    }
  }
  size_ = size;
  return true;
}

}  // namespace fido::rl::kernel
