// SPDX-License-Identifier: Apache-2.0
// ntoa/control/controller_features.hpp - the terms a controller type compiles in beyond the paper's scheme
// (NtoaController's Features): the joint-limit term and the clearance constraint of the damper mode.
#pragma once

namespace ntoa {

// An image pays (in flash) only for what its controller type names (each feature's flash and RAM on each
// core: the generated target table of docs/performance.md). A controller without a feature refuses
// parameters that ask for it (invalid_params, naming the field). The default, kDefault, leaves the clearance
// constraint out: its solver also doubles the compile time of every translation unit that instantiates a
// controller; name kAll (or kClearanceConstraint) to get the damper mode.
namespace controller_feature {
inline constexpr unsigned kJointLimitTerm = 1u << 0;
inline constexpr unsigned kClearanceConstraint = 1u << 1;
inline constexpr unsigned kPaperScheme = 0u;
inline constexpr unsigned kAll = kJointLimitTerm | kClearanceConstraint;
inline constexpr unsigned kDefault = kJointLimitTerm;
}  // namespace controller_feature

}  // namespace ntoa
