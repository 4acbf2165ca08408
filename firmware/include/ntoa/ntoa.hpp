// ntoa/ntoa.hpp - the whole firmware library: the NTOA scheme of Guo et al. (2018), eq. (6)-(7), with the
// kinematics, bounded SVD, geometry and escape velocity it is built from.
#pragma once

#include "ntoa/control/ntoa_controller.hpp"
#include "ntoa/kinematics/iiwa14.hpp"
#include "ntoa/kinematics/panda.hpp"
#include "ntoa/kinematics/pa10.hpp"
#include "ntoa/kinematics/ur5e.hpp"
#include "ntoa/scalar/fixed_eigen.hpp"
