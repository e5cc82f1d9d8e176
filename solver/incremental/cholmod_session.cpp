#include "solver/incremental/cholmod_session.h"

#include <cholmod.h>

namespace canyon {

CholmodSession::CholmodSession() : common_(std::make_unique<cholmod_common>()) {
  cholmod_common& c = *common_;
  cholmod_l_start(&c);
  c.print = 0;
  c.error_handler = nullptr;     // every call's status is checked by the caller
  c.supernodal = CHOLMOD_SIMPLICIAL;
  c.final_ll = 0;                // keep LDL'
  c.final_pack = 0;              // leave room in the columns for fill from updates:
  c.grow2 = 32;                  // a free column takes a state's fill (its block and the next one's) in place
  c.grow0 = 2.0;                 // and the factor has as much again at its end, for columns that move
  c.nmethods = 1;
  c.method[0].ordering = CHOLMOD_NATURAL;  // positions are already in elimination order
  c.postorder = 0;
}

CholmodSession::~CholmodSession() { cholmod_l_finish(common_.get()); }

}  // namespace canyon
