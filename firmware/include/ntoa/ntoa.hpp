// SPDX-License-Identifier: Apache-2.0
// ntoa/ntoa.hpp - the whole firmware library: the NTOA scheme of Guo et al. (2018), eq. (6)-(7), with the
// kinematics, bounded SVD, geometry and escape velocity it is built from, the built-in robots and the
// paper's circle task. The control-loop application over CAN is ntoa/app/control_loop.hpp.
#pragma once

#include "ntoa/control/ntoa_controller.hpp"
#include "ntoa/kinematics/forward_kinematics.hpp"
#include "ntoa/robots/iiwa14.hpp"
#include "ntoa/robots/pa10.hpp"
#include "ntoa/robots/panda.hpp"
#include "ntoa/robots/ur5e.hpp"
#include "ntoa/scalar/fixed_eigen.hpp"
#include "ntoa/task/circle_path.hpp"
#include "ntoa/task/paper_scenes.hpp"
