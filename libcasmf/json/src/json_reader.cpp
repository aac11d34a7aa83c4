#include "casmf/io/json_reader.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace casmf {

JsonReader::JsonReader(const nlohmann::json& j, std::string file, std::string prefix)
    : j_(j), file_(std::move(file)), prefix_(std::move(prefix)) {
  if (!j_.is_object()) throw InputError(file_, prefix_, "expected a JSON object");
}

void JsonReader::fail(const std::string& k, const std::string& what) const {
  throw InputError(file_, key(k), what);
}

bool JsonReader::has(const std::string& k) const {
  return j_.contains(k) && !j_.at(k).is_null();
}

const nlohmann::json& JsonReader::at(const std::string& k, const std::string& what) const {
  if (!has(k)) fail(k, what.empty() ? "missing" : "missing: expected " + what);
  return j_.at(k);
}

double JsonReader::number(const std::string& k, const std::string& what) const {
  const auto& v = at(k, what);
  if (!v.is_number()) fail(k, "expected " + what + ", got " + v.dump());
  const double x = v.get<double>();
  if (!std::isfinite(x)) fail(k, "expected a finite number: " + what);
  return x;
}

double JsonReader::number(const std::string& k, const std::string& what, double fallback) const {
  return has(k) ? number(k, what) : fallback;
}

double JsonReader::positive(const std::string& k, const std::string& what) const {
  const double x = number(k, what);
  if (!(x > 0.0)) fail(k, "expected " + what + " > 0, got " + at(k, what).dump());
  return x;
}

int JsonReader::integer(const std::string& k, const std::string& what) const {
  const auto& v = at(k, what);
  if (!v.is_number_integer()) fail(k, "expected " + what + " (an integer), got " + v.dump());
  return v.get<int>();
}

int JsonReader::integer(const std::string& k, const std::string& what, int fallback) const {
  return has(k) ? integer(k, what) : fallback;
}

bool JsonReader::boolean(const std::string& k) const {
  const auto& v = at(k, "true or false");
  if (!v.is_boolean()) fail(k, "expected true or false, got " + v.dump());
  return v.get<bool>();
}

bool JsonReader::boolean(const std::string& k, bool fallback) const {
  return has(k) ? boolean(k) : fallback;
}

std::string JsonReader::string(const std::string& k, const std::string& what) const {
  const auto& v = at(k, what);
  if (!v.is_string()) fail(k, "expected " + what + " (a string), got " + v.dump());
  return v.get<std::string>();
}

std::string JsonReader::string(const std::string& k, const std::string& what,
                               const std::string& fallback) const {
  return has(k) ? string(k, what) : fallback;
}

namespace {

// '"a"', '"a" or "b"', '"a", "b" or "c"'
std::string quoted_list(const std::vector<std::string>& names) {
  std::string t;
  for (std::size_t i = 0; i < names.size(); ++i)
    t += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + ("\"" + names[i] + "\"");
  return t;
}

}  // namespace

std::size_t JsonReader::choice(const std::string& k, const std::vector<std::string>& names) const {
  const std::string list = quoted_list(names);
  const std::string v = string(k, list);
  for (std::size_t i = 0; i < names.size(); ++i)
    if (v == names[i]) return i;
  fail(k, "expected " + list + ", got \"" + v + "\"");
}

std::size_t JsonReader::choice(const std::string& k, const std::vector<std::string>& names,
                               const std::string& fallback) const {
  if (has(k)) return choice(k, names);
  for (std::size_t i = 0; i < names.size(); ++i)
    if (fallback == names[i]) return i;
  throw std::logic_error("JsonReader::choice: the fallback is not one of the names");
}

JsonReader JsonReader::object(const std::string& k) const {
  const auto& v = at(k, "a JSON object");
  if (!v.is_object()) fail(k, "expected a JSON object, got " + v.dump());
  return JsonReader(v, file_, key(k));
}

void JsonReader::only(const std::set<std::string>& allowed) const {
  for (auto it = j_.begin(); it != j_.end(); ++it) {
    const std::string& k = it.key();
    if (allowed.count(k)) continue;
    if (allowed.count(k + "_C"))
      fail(k, "a temperature needs an explicit unit: write \"" + k + "_C\" (degrees Celsius)");
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    fail(k, "unknown key (expected one of: " + list + ")");
  }
}

nlohmann::json read_json_file(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw InputError(path, "", "cannot open the file");
  std::stringstream ss;
  ss << f.rdbuf();
  try {
    return nlohmann::json::parse(ss.str(), nullptr, true, /*ignore_comments=*/true);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path, "", std::string("not valid JSON: ") + e.what());
  }
}

}  // namespace casmf
