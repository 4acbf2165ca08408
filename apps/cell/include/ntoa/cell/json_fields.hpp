// ntoa/cell/json_fields.hpp - reading a JSON configuration field by field: each reader checks one value and
// throws a FieldError whose text names the field ("path.radius_m: must be > 0"); parse_json_text turns the
// first one into the one-line error a program prints (control characters escaped: one_line). Exceptions stay on the Linux side, never in firmware/.
#pragma once

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ntoa/scalar/types.hpp"

namespace ntoa::cell {

using nlohmann::json;

struct FieldError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline void only_keys(const json& j, const std::string& where, const std::vector<std::string>& allowed) {
  if (!j.is_object()) throw FieldError(where + ": expected an object");
  const std::set<std::string> keys(allowed.begin(), allowed.end());
  for (const auto& item : j.items()) {
    if (!keys.count(item.key())) throw FieldError(where + ": unknown field '" + item.key() + "'");
  }
}

// j[key], or FieldError "where.key: missing".
inline const json& field(const json& j, const char* key, const std::string& where) {
  if (!j.contains(key)) throw FieldError(where + "." + key + ": missing");
  return j[key];
}

inline double number(const json& j, const std::string& where) {
  if (!j.is_number()) throw FieldError(where + ": expected a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw FieldError(where + ": must be finite");
  return v;
}

inline bool boolean(const json& j, const std::string& where) {
  if (!j.is_boolean()) throw FieldError(where + ": expected true or false");
  return j.get<bool>();
}

inline double positive(const json& j, const std::string& where) {
  const double v = number(j, where);
  if (!(v > 0)) throw FieldError(where + ": must be > 0");
  return v;
}

inline double non_negative(const json& j, const std::string& where) {
  const double v = number(j, where);
  if (v < 0) throw FieldError(where + ": must be >= 0");
  return v;
}

template <int N>
Vector<double, N> vec(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != static_cast<std::size_t>(N)) {
    throw FieldError(where + ": expected an array of " + std::to_string(N) + " numbers");
  }
  Vector<double, N> v;
  for (int i = 0; i < N; ++i) v(i) = number(j[static_cast<std::size_t>(i)], where + "[" + std::to_string(i) + "]");
  return v;
}

// The N-vector j[key], or FieldError naming where.key.
template <int N>
Vector<double, N> vec_field(const json& j, const char* key, const std::string& where) {
  return vec<N>(field(j, key, where), where + "." + key);
}

// [roll, pitch, yaw] in rad as a rotation, in URDF's fixed-axis order: R = Rz(yaw) Ry(pitch) Rx(roll).
inline Matrix3<double> rpy_rotation(const json& j, const std::string& where) {
  const auto rpy = vec<3>(j, where);
  return (Eigen::AngleAxisd(rpy(2), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy(1), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy(0), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// A message fit for one line: the file's own text it quotes (a key, a type name) may hold control
// characters; each is written as \xNN.
inline std::string one_line(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u != 0x7F) {
      out += c;
      continue;
    }
    const char* digits = "0123456789abcdef";
    out += "\\x";
    out += digits[u >> 4];
    out += digits[u & 0x0F];
  }
  return out;
}

// Parses `text` (a file named `name` in the messages) and hands the document to `read`, which throws on a bad
// field. False with the one-line error on invalid JSON or a refused field.
template <typename Reader>
bool parse_json_text(const std::string& text, const std::string& name, Reader&& read, std::string& error) {
  try {
    read(json::parse(text));
  } catch (const json::parse_error& e) {
    error = one_line("scenario file '" + name + "' is not valid JSON: " + e.what());
    return false;
  } catch (const std::exception& e) {
    error = one_line("scenario file '" + name + "': " + e.what());
    return false;
  }
  return true;
}

inline bool read_text_file(const std::string& path, std::string& text, std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = "cannot open scenario file '" + path + "'";
    return false;
  }
  std::ostringstream all;
  all << in.rdbuf();
  text = all.str();
  return true;
}

}  // namespace ntoa::cell
