#pragma once
// The order in which the window's states are eliminated, chosen at each full refactorisation.
// CAMD (constrained approximate minimum degree, through CHOLMOD) orders the graph whose vertices
// are the states and whose edges are the factors, with three kinds of constraint sets:
//   - the `leading` oldest states, each in its own set and in time order, come first: they are the
//     ones expected to leave the window before the next refactorisation, and a state eliminated
//     first is marginalised by simply dropping its part of the factor;
//   - the newest state comes last: new states and factors then only touch the end of the factor;
//   - everything in between is ordered freely, to keep fill low.
// States are given in time order as indices 0..n-1; the result lists state indices in order.
#include <utility>
#include <vector>

namespace canyon {

std::vector<int> constrainedStateOrder(int num_states, const std::vector<std::pair<int, int>>& edges, int leading);

}  // namespace canyon
