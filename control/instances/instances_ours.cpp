// Our variant's controller, QihMpc<kOursHorizon, kOursHorizon>, and its QP, compiled once here
// (see instances_article.cpp for why one horizon per file).
#include "controller/controller_settings.hpp"
#include "mpc/qih_mpc.hpp"
#include "qp/qp_solver.hpp"

namespace usv {

static_assert(ctl::kOursHorizon == 20 && mpc::QihMpc<20, 20>::kDecision == 60,
              "the horizon changed: update the instances here and the extern templates of the headers");

template class qp::QpSolver<60, 60>;  // QihMpc<20, 20> and QihMpc<40, 20>
template class mpc::QihMpc<20, 20>;

}  // namespace usv
