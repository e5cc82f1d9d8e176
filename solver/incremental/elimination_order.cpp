#include "solver/incremental/elimination_order.h"

#include <cholmod.h>

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "solver/incremental/cholmod_session.h"

namespace canyon {

std::vector<int> constrainedStateOrder(int num_states, const std::vector<std::pair<int, int>>& edges, int leading) {
  std::vector<int> order(num_states);
  std::iota(order.begin(), order.end(), 0);
  leading = std::clamp(leading, 0, std::max(num_states - 1, 0));
  // Nothing left to choose: every state but the newest is pinned, or there are too few.
  if (num_states <= 2 || leading >= num_states - 2) return order;

  // Upper triangle of the state adjacency pattern (column j holds rows i < j).
  std::vector<std::vector<long>> column(num_states);
  for (auto [a, b] : edges) {
    if (a == b || a < 0 || b < 0 || a >= num_states || b >= num_states) continue;
    column[std::max(a, b)].push_back(std::min(a, b));
  }
  long nnz = 0;
  for (auto& c : column) {
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
    nnz += static_cast<long>(c.size());
  }
  CholmodSession session;
  cholmod_common* cc = session.get();
  cholmod_sparse* a = cholmod_l_allocate_sparse(num_states, num_states, std::max(nnz, 1L), 1, 1, 1, CHOLMOD_PATTERN, cc);
  auto* ap = static_cast<long*>(a->p);
  auto* ai = static_cast<long*>(a->i);
  long k = 0;
  for (int j = 0; j < num_states; ++j) {
    ap[j] = k;
    for (long i : column[j]) ai[k++] = i;
  }
  ap[num_states] = k;

  std::vector<SuiteSparse_long> member(num_states), perm(num_states);
  for (int i = 0; i < num_states; ++i) member[i] = i < leading ? i : leading;
  member[num_states - 1] = leading + 1;
  const int ok = cholmod_l_camd(a, nullptr, 0, member.data(), perm.data(), cc);
  cholmod_l_free_sparse(&a, cc);
  if (!ok) throw std::runtime_error("CAMD could not order the window (status " + std::to_string(cc->status) + ")");
  for (int i = 0; i < num_states; ++i) order[i] = static_cast<int>(perm[i]);
  return order;
}

}  // namespace canyon
