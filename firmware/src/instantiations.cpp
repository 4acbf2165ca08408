// SPDX-License-Identifier: Apache-2.0
// Explicit instantiations of the firmware templates for the shipped robots and scalar types. Compiling
// them here, with -fno-exceptions -fno-rtti and the project's warnings, proves the headers are firmware-clean
// (the controllers with every feature: the damper mode's solver included).
#include "ntoa/ntoa.hpp"

namespace ntoa {

template class JacobiSvd<double, 3, 7>;
template class JacobiSvd<float, 3, 7>;
template class JacobiSvd<double, 6, 7>;
template class JacobiSvd<float, 6, 7>;
template class NtoaController<Pa10Model<double>, 4, kPositionTask, controller_feature::kAll>;
template class NtoaController<Pa10Model<double>, 4>;  // the default features: no solver in the workspace
template class NtoaController<Pa10Model<float>, 4, kPositionTask, controller_feature::kAll>;
template class JacobiSvd<Q32, 3, 7>;
template class NtoaController<Pa10Model<Q32>, 4, kPositionTask, controller_feature::kAll>;

}  // namespace ntoa
