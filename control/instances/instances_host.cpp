// The sizes of the fine horizon (every program below kFinePeriodS, usv-fw too since it plans what
// the simulator plans: ctl::horizon_for) and those only usv-qp runs, compiled once here (see
// instances_article.cpp for why apart from the other horizons).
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
