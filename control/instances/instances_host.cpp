// The sizes only the host tools run (usv-sim below kFinePeriodS, usv-qp), compiled once here, in
// an object of their own so that usv-fw does not link them (see instances_article.cpp).
#include "controller/controller_settings.hpp"
#include "mpc/qih_mpc.hpp"
#include "qp/qp_solver.hpp"

namespace usv {

static_assert(ctl::kFineHorizon == 40 && ctl::kFineControlHorizon == 20 && mpc::QihMpc<40, 20>::kDecision == 60,
              "the fine horizon changed: update the instance here and the extern templates of the headers");

template class qp::QpSolver<21, 35>;   // usv-qp on the state14 sequence
template class qp::QpSolver<60, 120>;  // usv-qp on any other size (padded)
template class mpc::QihMpc<40, 20>;    // ours below kFinePeriodS (kFineHorizon, kFineControlHorizon)

}  // namespace usv
