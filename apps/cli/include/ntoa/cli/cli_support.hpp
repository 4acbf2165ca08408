// SPDX-License-Identifier: Apache-2.0
// ntoa/cli/cli_support.hpp - what every program's command line shares (CLI11): one-line errors naming the
// option, repeated options refused, output paths checked before a run, the scalar vocabulary
// double|float|fixed, and the exit codes 0 ok, 1 the outcome was not ok, 2 bad input (ntoa-controller adds
// 3, ended in SAFE_STOP or FAULT: a controller's own state, not a run's outcome).
#pragma once

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <unistd.h>

#include <CLI/CLI.hpp>

#include "ntoa/enum_names.hpp"
#include "ntoa/control/scheme_params.hpp"
#include "ntoa/scalar/scalar_kind.hpp"

namespace ntoa::cli {

constexpr int kExitOk = 0;
constexpr int kExitOutcome = 1;
constexpr int kExitUsage = 2;

// Every option of `app` and its subcommands refuses a second occurrence.
inline void strict_options(CLI::App& app) {
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::Throw);
  app.set_help_flag("-h,--help", "print this help and exit");
}

inline void collect_options(const CLI::App& app, std::vector<const CLI::Option*>& out) {
  for (const CLI::Option* o : app.get_options()) out.push_back(o);
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) collect_options(*sub, out);
}

// CLI11 takes the token after an option as its value even when it is another option (`--kp --ki 5`
// would set kP to "--ki"); refused here. Values may still be negative numbers ("-5").
inline void refuse_options_as_values(const CLI::App& app, int argc, char** argv) {
  std::vector<const CLI::Option*> options;
  collect_options(app, options);
  for (int i = 1; i + 1 < argc; ++i) {
    const std::string token = argv[i], next = argv[i + 1];
    if (token.rfind("--", 0) != 0 || next.rfind("--", 0) != 0) continue;
    for (const CLI::Option* o : options) {
      if (o->check_lname(token.substr(2)) && o->get_items_expected_min() > 0) {
        throw CLI::ArgumentMismatch(token + ": needs a value, got the option '" + next + "'");
      }
    }
  }
}

// Parses; returns -1 to go on, or the exit code (help printed: 0; an error printed as one line: 2).
inline int parse(CLI::App& app, int argc, char** argv) {
  try {
    const auto commands = app.get_subcommands([](const CLI::App*) { return true; });
    std::string list;
    bool known = false;
    for (const CLI::App* c : commands) {
      list += (list.empty() ? "" : ", ") + c->get_name();
      known = known || (argc > 1 && c->get_name() == argv[1]);
    }
    if (!commands.empty() && argc > 1 && argv[1][0] != '-' && !known) {
      throw CLI::ExtrasError("unknown command '" + std::string(argv[1]) + "' (" + list + ")",
                             CLI::ExitCodes::ExtrasError);
    }
    refuse_options_as_values(app, argc, argv);
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::printf("%s", app.help("", CLI::AppFormatMode::Normal).c_str());
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    const CLI::App* failed = &app;
    for (const CLI::App* sub : app.get_subcommands()) failed = sub;
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
      if (failed == &app && argc > 1 && sub->get_name() == argv[1]) failed = sub;  // refused before CLI11 parsed it
    }
    std::string what = e.what();
    for (auto& c : what) c = c == '\n' ? ' ' : c;
    std::fprintf(stderr, "%s: %s (try %s --help)\n", app.get_name().c_str(), what.c_str(),
                 (failed == &app ? app.get_name() : app.get_name() + " " + failed->get_name()).c_str());
    return kExitUsage;
  }
  return -1;
}

inline int usage_error(const std::string& program, const std::string& message) {
  std::fprintf(stderr, "%s: %s\n", program.c_str(), message.c_str());
  return kExitUsage;
}

// A file the program will write: its folder exists and is writable, and it is not a folder itself.
// `stdout_dash`: "-" means stdout (only where the program honours it).
inline CLI::Validator writable_file(bool stdout_dash = false) {
  return CLI::Validator(
      [stdout_dash](std::string& path) -> std::string {
        if (path.empty()) return "an empty path";
        if (path == "-") return stdout_dash ? "" : "'-' (stdout) is not offered here; give a file";
        if (CLI::ExistingDirectory(path).empty()) return "'" + path + "' is a folder";
        const auto slash = path.find_last_of('/');
        const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
        if (access(dir.c_str(), W_OK) != 0) return "cannot write into '" + dir + "' (missing or not writable)";
        return "";
      },
      stdout_dash ? "FILE|-" : "FILE");
}

inline std::string range_text(double lo, double hi) {
  char buf[64];
  if (std::isinf(hi))
    std::snprintf(buf, sizeof buf, ">= %g", lo);
  else
    std::snprintf(buf, sizeof buf, "in [%g, %g]", lo, hi);
  return buf;
}

// A finite number in [lo, hi] (CLI11 alone would take "nan" and "inf").
inline CLI::Validator number_in(double lo, double hi = HUGE_VAL) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        double x = 0;
        if (!CLI::detail::lexical_cast(text, x) || !std::isfinite(x)) return "'" + text + "' is not a finite number";
        if (x < lo || x > hi) return text + " is not " + range_text(lo, hi);
        return "";
      },
      range_text(lo, hi));
}

// A non-negative decimal integer (CLI11 alone would wrap "-3" around to 2^64 - 3).
inline CLI::Validator count() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const bool digits =
            !text.empty() && text.size() <= 19 && text.find_first_not_of("0123456789") == std::string::npos;
        return digits ? "" : "'" + text + "' is not a non-negative integer";
      },
      "INTEGER >= 0");
}

// An option whose value is one of an enum's names (its enum_names table), stored as that enumerator.
template <typename Enum, std::size_t N>
CLI::Option* add_choice(CLI::App& app, const std::string& name, Enum& out, const std::array<const char*, N>& names,
                        const std::string& help) {
  std::string list;
  for (const char* n : names) list += (list.empty() ? "" : "|") + std::string(n);
  const CLI::Validator member(
      [&names, list](std::string& text) -> std::string {
        Enum ignored{};
        return enum_from_name(text.c_str(), names, ignored) ? "" : "'" + text + "' is not one of " + list;
      },
      list);
  return app
      .add_option_function<std::string>(
          name, [&out, &names](const std::string& text) { enum_from_name(text.c_str(), names, out); }, help)
      ->check(member);
}

inline CLI::Option* add_scalar_option(CLI::App& app, ScalarKind& out) {
  return add_choice(app, "--scalar", out, kScalarKindNames,
                    "the controller's arithmetic: double, float or fixed (Q31.32; default double)");
}

inline CLI::Option* add_scheme_option(CLI::App& app, SchemeKind& out) {
  return add_choice(app, "--scheme", out, kSchemeKindNames, "the scheme (default ntoa)");
}

}  // namespace ntoa::cli
