#include "solver/incremental/triangular_rows.h"

#include <algorithm>
#include <cmath>
#include <functional>

namespace canyon {

void TriangularRows::reset(long size) {
  rows_.assign(size, {});
  rhs_.assign(size, 0.0);
  queued_.assign(size, 0);
}

void TriangularRows::setRow(long p, std::vector<Entry> entries, double rhs) {
  rows_[p] = std::move(entries);
  rhs_[p] = rhs;
}

void TriangularRows::clearRow(long p) {
  rows_[p].clear();
  rhs_[p] = 0.0;
}

namespace {

// Applies [x'; y'] = f(x, y) entry-wise over the union of two sorted patterns; y's entry at the
// pivot (the first of `row`) is dropped from y', where the rotation makes it zero.
template <typename Rotation>
void rotatePair(const std::vector<TriangularRows::Entry>& row, const std::vector<TriangularRows::Entry>& a,
                long pivot, Rotation rotate, std::vector<TriangularRows::Entry>& row_out,
                std::vector<TriangularRows::Entry>& a_out) {
  row_out.clear();
  a_out.clear();
  size_t i = 0, j = 0;
  while (i < row.size() || j < a.size()) {
    long col;
    double x = 0.0, y = 0.0;
    if (j >= a.size() || (i < row.size() && row[i].first < a[j].first)) {
      col = row[i].first;
      x = row[i++].second;
    } else if (i >= row.size() || a[j].first < row[i].first) {
      col = a[j].first;
      y = a[j++].second;
    } else {
      col = row[i].first;
      x = row[i++].second;
      y = a[j++].second;
    }
    double xn, yn;
    rotate(x, y, xn, yn);
    row_out.emplace_back(col, xn);
    if (col != pivot) a_out.emplace_back(col, yn);
  }
}

}  // namespace

void TriangularRows::fold(std::vector<Entry> a, double beta) {
  while (!a.empty()) {
    const long k = a.front().first;
    const double ak = a.front().second;
    if (ak == 0.0) { a.erase(a.begin()); continue; }
    std::vector<Entry>& r = rows_[k];
    if (r.empty() || r.front().first != k || r.front().second == 0.0) {
      // An empty (free) row takes the new row as it is.
      if (!r.empty() && r.front().first == k) {
        // A zero pivot with entries to its right: combine as a rotation with c = 0, s = 1.
        const double rk = rhs_[k];
        rotatePair(r, a, k, [](double x, double y, double& xn, double& yn) { xn = y; yn = -x; }, merged_row_, merged_a_);
        r.swap(merged_row_);
        a.swap(merged_a_);
        rhs_[k] = beta;
        beta = -rk;
        continue;
      }
      rows_[k] = std::move(a);
      rhs_[k] = beta;
      return;
    }
    const double rkk = r.front().second;
    const double h = std::hypot(rkk, ak);
    const double c = rkk / h, s = ak / h;
    rotatePair(r, a, k, [c, s](double x, double y, double& xn, double& yn) { xn = c * x + s * y; yn = c * y - s * x; },
               merged_row_, merged_a_);
    r.swap(merged_row_);
    a.swap(merged_a_);
    const double rk = rhs_[k];
    rhs_[k] = c * rk + s * beta;
    beta = c * beta - s * rk;
  }
}

bool TriangularRows::unfold(std::vector<Entry> a, double beta) {
  while (!a.empty()) {
    const long k = a.front().first;
    const double ak = a.front().second;
    if (ak == 0.0) { a.erase(a.begin()); continue; }
    std::vector<Entry>& r = rows_[k];
    if (r.empty() || r.front().first != k) return false;
    const double rkk = r.front().second;
    const double shrunk2 = (rkk - ak) * (rkk + ak);
    if (!(shrunk2 > 0.0)) return false;
    const double shrunk = std::sqrt(shrunk2);
    const double c = rkk / shrunk, s = ak / shrunk;  // c^2 - s^2 = 1
    // r' = c r - s a;  a' = (a - s r') / c   (mixed form: a' from the new row)
    rotatePair(r, a, k, [c, s](double x, double y, double& xn, double& yn) {
      xn = c * x - s * y;
      yn = (y - s * xn) / c;
    }, merged_row_, merged_a_);
    r.swap(merged_row_);
    a.swap(merged_a_);
    const double rk = c * rhs_[k] - s * beta;
    beta = (beta - s * rk) / c;
    rhs_[k] = rk;
  }
  return true;
}

void TriangularRows::forwardUpdate(std::vector<double>& g, const std::vector<long>& starts) {
  // Increasing order: a position is visited after every descendant that writes to it.
  queued_.resize(rows_.size(), 0);
  walk_.clear();
  for (long p : starts)
    if (!queued_[p]) { queued_[p] = 1; walk_.push_back(p); }
  const auto later = std::greater<long>();
  std::make_heap(walk_.begin(), walk_.end(), later);
  while (!walk_.empty()) {
    std::pop_heap(walk_.begin(), walk_.end(), later);
    const long j = walk_.back();
    walk_.pop_back();
    queued_[j] = 0;
    const std::vector<Entry>& r = rows_[j];
    const double gj = g[j];
    g[j] = 0.0;
    if (r.empty() || r.front().second == 0.0) continue;  // an undetermined row carries nothing
    const double dc = gj / r.front().second;
    rhs_[j] += dc;
    for (size_t q = 1; q < r.size(); ++q) g[r[q].first] -= r[q].second * dc;
    if (r.size() > 1 && !queued_[r[1].first]) {
      // Every position this row wrote to is an ancestor: following parents reaches them all.
      queued_[r[1].first] = 1;
      walk_.push_back(r[1].first);
      std::push_heap(walk_.begin(), walk_.end(), later);
    }
  }
}

size_t TriangularRows::storedEntries() const {
  size_t n = rhs_.size() + merged_row_.capacity() + merged_a_.capacity() + walk_.capacity() + queued_.size();
  for (const auto& r : rows_) n += r.capacity();
  return n;
}

}  // namespace canyon
