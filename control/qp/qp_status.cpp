#include "qp/qp_solver.hpp"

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

// Instantiate the MPC sizes here so control/ compile flags (-fno-exceptions, warnings) see them.
template class QpSolver<21, 21>;
template class QpSolver<21, 35>;

}  // namespace usv::qp
