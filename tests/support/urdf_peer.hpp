// SPDX-License-Identifier: Apache-2.0
// urdf_peer.hpp - a KDL chain read by Debian's kdl_parser from a URDF file: the reference for the built-in
// robots, typed from the manufacturers' published joint origins (tests/support/urdf), not from ntoa's DH rows.
#pragma once

#include <stdexcept>
#include <string>

#include <kdl/chain.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

namespace ntoa::test {

inline KDL::Chain urdf_chain(const std::string& file, const std::string& base, const std::string& tip) {
  KDL::Tree tree;
  if (!kdl_parser::treeFromFile(file, tree)) throw std::runtime_error("kdl_parser cannot read " + file);
  KDL::Chain chain;
  if (!tree.getChain(base, tip, chain)) throw std::runtime_error(file + ": no chain from " + base + " to " + tip);
  return chain;
}

}  // namespace ntoa::test
