// SPDX-License-Identifier: Apache-2.0
// ntoa-robot: the URDF importer. Reads a URDF file with urdfdom, takes the chain from --base to --tip and
// writes it as a scenario file's robot block (JSON) and as a C++ header with a constexpr RobotSpec a firmware
// build can include (host_sim/robot/urdf_import.hpp says how the DH rows are found).
//   ntoa-robot FILE.urdf --base LINK --tip LINK [--json OUT] [--header OUT] [--name ID] ...
// Without --json or --header the robot block goes to stdout. Exit: 0 written, 2 bad input (a joint the
// firmware cannot represent, a chain that does not connect, an unreadable file: one line naming it).
#include <cctype>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "ntoa/cli/cli_support.hpp"
#include "robot/urdf_import.hpp"

namespace {

int usage_error(const std::string& m) { return ntoa::cli::usage_error("ntoa-robot", m); }

// A C++ identifier not reserved to the implementation (no leading underscore).
bool valid_identifier(const std::string& s) {
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0])) || s[0] == '_') return false;
  for (const char c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
  }
  return true;
}

// The URDF's robot name as a C++ identifier: other characters become '_'.
std::string identifier_of(const std::string& name) {
  std::string id;
  for (const char c : name) id += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  if (id.empty() || std::isdigit(static_cast<unsigned char>(id[0])) || id[0] == '_') id = "robot_" + id;
  return id;
}

bool write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  return static_cast<bool>(out);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ntoa-robot: a URDF chain as an ntoa robot (scenario robot block and constexpr C++ header)",
               "ntoa-robot"};
  ntoa::cli::strict_options(app);
  std::string file, json_out, header_out, name;
  ntoa::robot::ImportOptions options;
  app.add_option("urdf", file, "the URDF file")->required()->check(CLI::ExistingFile);
  app.add_option("--base", options.base_link, "the link the chain starts from (the robot's base)")->required();
  app.add_option("--tip", options.tip_link, "the link the chain ends at (flange or tool)")->required();
  app.add_option("--json", json_out, "write the scenario robot block here")->check(ntoa::cli::writable_file());
  app.add_option("--header", header_out, "write the C++ header here")->check(ntoa::cli::writable_file());
  app.add_option("--name", name, "C++ identifier of the header's spec and model (default: the URDF robot's name)");
  app.add_option("--max-acceleration", options.max_acceleration_radps2,
                 "acceleration limit of every joint in rad/s^2 (URDF has none; default 5)")
      ->check(ntoa::cli::number_in(1e-3, 1e4));
  app.add_option("--link-radius", options.link_radius_m, "radius of every link capsule in m (default 0)")
      ->check(ntoa::cli::number_in(0, 1));
  if (const int rc = ntoa::cli::parse(app, argc, argv); rc >= 0) return rc;
  if (!name.empty() && !valid_identifier(name)) return usage_error("--name: '" + name + "' is not a C++ identifier");

  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  if (!in) return usage_error("cannot read '" + file + "'");
  ntoa::robot::ImportedRobot robot;
  std::string error;
  if (!ntoa::robot::import_urdf(text.str(), file, options, robot, error)) return usage_error(error);

  const std::string json = ntoa::robot::robot_block_json(robot);
  if (json_out.empty() && header_out.empty()) std::fputs(json.c_str(), stdout);
  if (!json_out.empty() && !write_file(json_out, json)) return usage_error("--json: cannot write '" + json_out + "'");
  if (!header_out.empty() &&
      !write_file(header_out, ntoa::robot::robot_header(robot, name.empty() ? identifier_of(robot.name) : name))) {
    return usage_error("--header: cannot write '" + header_out + "'");
  }
  if (!json_out.empty() || !header_out.empty()) {
    std::fprintf(stderr, "ntoa-robot: %s: %zu joints, %zu links\n", robot.source.c_str(), robot.joints.size(),
                 robot.links.size());
  }
  return ntoa::cli::kExitOk;
}
