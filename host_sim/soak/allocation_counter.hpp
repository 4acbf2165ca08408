// SPDX-License-Identifier: Apache-2.0
// allocation_counter.hpp - counts every heap allocation of the process (the soak's loop must make none
// after start-up). The replacement operator new lives in its own translation unit, so no caller inlines it.
#pragma once

long allocations_so_far();
