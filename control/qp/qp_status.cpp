#include "qp/qp_types.hpp"

namespace usv::qp {

const char* to_string(QpStatus status) {
  switch (status) {
    case QpStatus::optimal:
      return "optimal";
    case QpStatus::infeasible:
      return "infeasible";
    case QpStatus::iteration_limit:
      return "iteration_limit";
    case QpStatus::not_convex:
      return "not_convex";
    case QpStatus::invalid:
      return "invalid";
  }
  return "invalid";
}

}  // namespace usv::qp
