#include "qp/qp_types.hpp"

namespace usv::qp {

const char* to_string(QpStatus status) {
  switch (status) {
    case QpStatus::kOptimal:
      return "optimal";
    case QpStatus::kInfeasible:
      return "infeasible";
    case QpStatus::kIterationLimit:
      return "iteration_limit";
    case QpStatus::kNotConvex:
      return "not_convex";
    case QpStatus::kInvalid:
      return "invalid";
    case QpStatus::kIllConditioned:
      return "ill_conditioned";
  }
  return "invalid";
}

}  // namespace usv::qp
