// SPDX-License-Identifier: Apache-2.0
// ntoa/control/saturation_window.hpp - the part of a fixed-point type's sticky saturation flag
// that belongs to one evaluation (cleared on entry, read on exit, what was raised before restored).
#pragma once

#include "ntoa/scalar/scalar_traits.hpp"

namespace ntoa {

// The scalar type's saturation flag is one per type (a sticky flag, like a DSP's); each evaluation reads
// only its own part of it: cleared on entry, read on exit, what was raised before restored. So controllers
// of one fixed-point type see each other's clamps only if one preempts another mid-step: run them in one
// task (or at one interrupt priority).
template <typename Scalar>
class SaturationWindow {
 public:
  SaturationWindow() : raised_before_(ScalarTraits<Scalar>::saturation_occurred()) {
    ScalarTraits<Scalar>::clear_saturation();
  }
  ~SaturationWindow() {
    if (raised_before_) ScalarTraits<Scalar>::raise_saturation();
  }
  SaturationWindow(const SaturationWindow&) = delete;
  SaturationWindow& operator=(const SaturationWindow&) = delete;
  SaturationWindow(SaturationWindow&&) = delete;
  SaturationWindow& operator=(SaturationWindow&&) = delete;
  bool occurred() const { return ScalarTraits<Scalar>::saturation_occurred(); }

 private:
  bool raised_before_;
};

}  // namespace ntoa
