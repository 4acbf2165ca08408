// SPDX-License-Identifier: Apache-2.0
// ntoa/cell/refusal.hpp - a refused input as a value: the option or field the user must change ("--rate",
// "obstacles[2]", "task", "theta0_rad[3]") and the reason, kept apart, and the one line a program prints for
// it. A check of an input returns a MaybeRefusal: std::nullopt when the input is accepted.
#pragma once

#include <optional>
#include <string>
#include <utility>

namespace ntoa::cell {

struct Refusal {
  // A refusal whose line is "field: reason".
  Refusal(std::string field_name, std::string why) : field(std::move(field_name)), reason(std::move(why)) {}

  // The option or field the user must change; for a combination of options, the one the line asks for.
  std::string field;
  std::string reason;  // the line after "field: ", or the whole line when the field does not lead it
  // Where the refused value was found, written before the field ("--scenario point"); empty at the top.
  std::string context;
  bool field_leads = true;  // the line is "field: reason"; false: the reason names the field in its own words

  // A refusal whose line is `line` alone: "--bus socketcan needs --can IF" refuses "--can".
  static Refusal in_words(std::string field, std::string line) {
    Refusal r(std::move(field), std::move(line));
    r.field_leads = false;
    return r;
  }

  // The one line: "context: field: reason", without the parts that are empty or not shown.
  std::string message() const {
    std::string line = context.empty() ? std::string() : context + ": ";
    if (field_leads) line += field + ": ";
    return line + reason;
  }

  // The same refusal, found in `where` ("--scenario point", "--inputs bus").
  Refusal within(const std::string& where) const {
    Refusal r = *this;
    r.context = context.empty() ? where : where + ": " + context;
    return r;
  }
};

using MaybeRefusal = std::optional<Refusal>;

}  // namespace ntoa::cell
