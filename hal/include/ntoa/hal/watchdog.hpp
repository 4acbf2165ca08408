// SPDX-License-Identifier: Apache-2.0
// ntoa/hal/watchdog.hpp - the hardware watchdog the control loop kicks once per completed cycle: if the
// loop hangs (or a cycle never finishes), the watchdog resets the controller and the drives' command
// timeout stops the arm.
#pragma once

namespace ntoa::hal {

class Watchdog {
 public:
  virtual void kick() = 0;

 protected:
  ~Watchdog() = default;  // not deleted through the interface: no deleting destructor, no operator delete
};

}  // namespace ntoa::hal
