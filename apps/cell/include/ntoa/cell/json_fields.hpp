// SPDX-License-Identifier: Apache-2.0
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

// Where in the document a parse error lies, as a field path ("path.radius_m", "obstacles[1].position_m[2]"):
// a SAX pass that follows the keys and array indices up to the error. Empty at the top level.
class ErrorPath final : public nlohmann::json_sax<json> {
 public:
  static std::string of(const std::string& text) {
    ErrorPath p;
    json::sax_parse(text, &p);
    return p.path_;
  }
  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  // A number beyond double's range arrives as infinity (the DOM parser's "number overflow"): the error is here.
  bool number_float(number_float_t v, const string_t&) override { return value() && (std::isfinite(v) || record()); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override { return open(false); }
  bool key(string_t& k) override { return levels_.back().key = k, true; }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(true); }
  bool end_array() override { return close(); }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
    if (!levels_.empty() && levels_.back().array) ++levels_.back().index;  // the element that failed
    return record();
  }

 private:
  struct Level {
    bool array = false;
    long index = -1;
    std::string key;
  };
  bool value() {
    if (!levels_.empty() && levels_.back().array) ++levels_.back().index;
    return true;
  }
  bool open(bool array) {
    value();
    levels_.push_back({array, -1, {}});
    return true;
  }
  bool close() {
    levels_.pop_back();
    return true;
  }
  bool record() {  // the path to here; false stops the parse
    for (const Level& l : levels_) {
      if (l.array)
        path_ += "[" + std::to_string(l.index) + "]";
      else if (!l.key.empty())
        path_ += (path_.empty() ? "" : ".") + l.key;
    }
    return false;
  }
  std::vector<Level> levels_;
  std::string path_;
};

// Parses `text` (a file named `name` in the messages) and hands the document to `read`, which throws on a bad
// field. False with the one-line error on invalid JSON or a refused field.
template <typename Reader>
bool parse_json_text(const std::string& text, const std::string& name, Reader&& read, std::string& error) {
  json document;
  try {
    document = json::parse(text);
  } catch (const json::exception& e) {  // a syntax error, or a number no double holds
    const std::string at = ErrorPath::of(text);
    error =
        one_line("scenario file '" + name + "' is not valid JSON" + (at.empty() ? "" : " at " + at) + ": " + e.what());
    return false;
  }
  try {
    read(document);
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
