#include "solver/incremental/cholmod_session.h"

namespace canyon {

CholmodSession::CholmodSession() {
  cholmod_l_start(&common_);
  common_.print = 0;
  common_.error_handler = nullptr;     // every call's status is checked by the caller
  common_.supernodal = CHOLMOD_SIMPLICIAL;
  common_.final_ll = 0;                // keep LDL'
  common_.final_pack = 0;              // leave room in the columns for fill from updates
  common_.nmethods = 1;
  common_.method[0].ordering = CHOLMOD_NATURAL;  // positions are already in elimination order
  common_.postorder = 0;
  common_.grow0 = 2.0;                 // when the factor must grow, double it (amortised)
}

CholmodSession::~CholmodSession() { cholmod_l_finish(&common_); }

}  // namespace canyon
