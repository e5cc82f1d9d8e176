#pragma once
// A CHOLMOD workspace (cholmod_common, 64-bit "cholmod_l_" API, which SPQR also uses) set up for
// factorisations that will be updated: simplicial LDL' (cholmod_updown needs it), the caller's
// column order kept as is (natural ordering, no postordering), columns left with room to grow.
// The CHOLMOD types are only declared here, so that users of the solver need no SuiteSparse headers.
#include <memory>

struct cholmod_common_struct;
struct cholmod_factor_struct;
struct cholmod_dense_struct;

namespace canyon {

class CholmodSession {
 public:
  CholmodSession();
  ~CholmodSession();
  CholmodSession(const CholmodSession&) = delete;
  CholmodSession& operator=(const CholmodSession&) = delete;

  cholmod_common_struct* get() { return common_.get(); }

 private:
  std::unique_ptr<cholmod_common_struct> common_;
};

}  // namespace canyon
