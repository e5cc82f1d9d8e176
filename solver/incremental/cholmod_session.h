#pragma once
// A CHOLMOD workspace (cholmod_common, 64-bit "cholmod_l_" API, which SPQR also uses) set up for
// factorisations that will be updated: simplicial LDL' (cholmod_updown needs it), the caller's
// column order kept as is (natural ordering, no postordering), columns left with room to grow.
#include <cholmod.h>

namespace canyon {

class CholmodSession {
 public:
  CholmodSession();
  ~CholmodSession();
  CholmodSession(const CholmodSession&) = delete;
  CholmodSession& operator=(const CholmodSession&) = delete;

  cholmod_common* get() { return &common_; }

 private:
  cholmod_common common_;
};

}  // namespace canyon
