#include "seqsync/sim/outcome.hpp"

namespace seqsync::sim {

const char* to_string(OutcomeStatus s) {
  switch (s) {
    case OutcomeStatus::pending:
      return "pending";
    case OutcomeStatus::success:
      return "success";
    case OutcomeStatus::failure:
      return "failure";
  }
  return "?";
}

}  // namespace seqsync::sim
