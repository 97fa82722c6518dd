#include "yaml_reader.hpp"

#include <cmath>
#include <fstream>

namespace helix::config {

YamlField YamlField::load_file(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file, 0, "", "cannot open file");
  try {
    YAML::Node root = YAML::Load(in);
    if (!root.IsMap()) throw InputError(file, 1, "", "expected a mapping at the top level");
    return YamlField(root, file, "");
  } catch (const YAML::ParserException& e) {
    throw InputError(file, e.mark.line + 1, "", "YAML syntax error: " + e.msg);
  }
}

int YamlField::line() const {
  const YAML::Mark m = node_.Mark();
  return m.line >= 0 ? m.line + 1 : 0;
}

void YamlField::fail(const std::string& problem) const {
  throw InputError(file_, line(), path_, problem);
}

std::string YamlField::child_path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

bool YamlField::has(const std::string& key) const { return node_.IsMap() && node_[key]; }

YamlField YamlField::operator[](const std::string& key) const {
  if (!node_.IsMap()) fail("expected a mapping with key '" + key + "'");
  YAML::Node child = node_[key];
  if (!child) throw InputError(file_, line(), child_path(key), "missing key");
  return YamlField(child, file_, child_path(key));
}

size_t YamlField::size() const {
  if (!node_.IsSequence()) fail("expected a list");
  return node_.size();
}

YamlField YamlField::at(size_t index) const {
  if (!node_.IsSequence() || index >= node_.size()) fail("expected a list");
  return YamlField(node_[index], file_, path_ + "[" + std::to_string(index) + "]");
}

double YamlField::as_double() const {
  if (!node_.IsScalar()) fail("expected a number");
  const std::string text = node_.Scalar();
  try {
    size_t used = 0;
    const double value = std::stod(text, &used);
    if (used != text.size() || !std::isfinite(value)) fail("expected a finite number, got '" + text + "'");
    return value;
  } catch (const std::logic_error&) {
    fail("expected a number, got '" + text + "'");
  }
}

double YamlField::as_positive_double() const {
  const double value = as_double();
  if (!(value > 0.0)) fail("must be positive, got " + node_.Scalar());
  return value;
}

int YamlField::as_int() const {
  const double value = as_double();
  if (value != std::floor(value) || std::abs(value) > 2e9) {
    fail("expected an integer, got '" + node_.Scalar() + "'");
  }
  return static_cast<int>(value);
}

bool YamlField::as_bool() const {
  if (!node_.IsScalar()) fail("expected true or false");
  const std::string& t = node_.Scalar();
  if (t == "true") return true;
  if (t == "false") return false;
  fail("expected true or false, got '" + t + "'");
}

std::string YamlField::as_string() const {
  if (!node_.IsScalar()) fail("expected a string");
  return node_.Scalar();
}

std::vector<double> YamlField::as_doubles(size_t expected_count) const {
  if (!node_.IsSequence()) fail("expected a list of " + std::to_string(expected_count) + " numbers");
  if (node_.size() != expected_count) {
    fail("expected " + std::to_string(expected_count) + " numbers, got " +
         std::to_string(node_.size()));
  }
  std::vector<double> out;
  out.reserve(expected_count);
  for (size_t i = 0; i < expected_count; ++i) out.push_back(at(i).as_double());
  return out;
}

std::vector<std::string> YamlField::keys() const {
  if (!node_.IsMap()) fail("expected a mapping");
  std::vector<std::string> out;
  for (const auto& kv : node_) out.push_back(kv.first.as<std::string>());
  return out;
}

void YamlField::expect_only_keys(const std::vector<std::string>& allowed) const {
  if (!node_.IsMap()) fail("expected a mapping");
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    bool known = false;
    for (const auto& a : allowed) known = known || (a == key);
    if (!known) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      const YAML::Mark m = kv.first.Mark();
      throw InputError(file_, m.line >= 0 ? m.line + 1 : 0, child_path(key),
                       "unknown key (expected one of: " + list + ")");
    }
  }
}

}  // namespace helix::config
