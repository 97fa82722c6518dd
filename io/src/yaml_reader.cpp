#include "helix/io/yaml_reader.hpp"

#include <yaml-cpp/eventhandler.h>

#include <cmath>
#include <map>
#include <sstream>

#include "helix/io/input_file.hpp"

namespace helix::config {
namespace {

int line_of(const YAML::Mark& m) { return m.line >= 0 ? m.line + 1 : 0; }

// The deepest nesting of flow collections ([...], {...}) in the text, so that yaml-cpp's
// recursive parser never meets "[[[[..." deep enough to overflow the stack. Counts only
// brackets where a flow collection can start (after a line start, ':', ',', '-', '?' or
// another bracket; outside quotes and comments): "a[b" in a plain scalar opens nothing.
// Returns the line where kMaxFlowDepth is first exceeded, 0 when it never is.
int line_beyond_flow_depth(const std::string& text, int max_depth) {
  int depth = 0;
  int line = 1;
  char previous = '\n';  // last character that is not a space
  char quote = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') ++line;
    if (quote != 0) {
      if (c == '\\' && quote == '"') {
        ++i;
      } else if (c == quote) {
        quote = 0;
        previous = c;
      }
      continue;
    }
    if (c == '#' && (i == 0 || text[i - 1] == ' ' || text[i - 1] == '\t' || text[i - 1] == '\n')) {
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r') continue;
    const bool can_open = previous == '\n' || previous == ':' || previous == ',' || previous == '-' ||
                          previous == '?' || previous == '[' || previous == '{';
    if ((c == '"' || c == '\'') && can_open) {
      quote = c;
    } else if ((c == '[' || c == '{') && can_open) {
      if (++depth > max_depth) return line;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
    previous = c;
  }
  return 0;
}

// Walks the parser's events (aliases are not expanded, so this is linear in the text) and
// throws at the second occurrence of a key in one mapping, naming both lines.
class DuplicateKeyCheck final : public YAML::EventHandler {
 public:
  explicit DuplicateKeyCheck(std::string file) : file_(std::move(file)) {}

  int documents() const { return documents_; }

  void OnDocumentStart(const YAML::Mark&) override { ++documents_; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { leaf(mark, nullptr); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { leaf(mark, nullptr); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t, const std::string& value) override {
    leaf(mark, &value);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    open(mark, false);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    open(mark, true);
  }
  void OnMapEnd() override { close(); }

 private:
  struct Collection {
    bool is_map = false;
    std::string path;
    bool at_key = true;       // maps: the next node is a key
    std::string key;          // maps: the key whose value comes next
    size_t index = 0;         // sequences: the next element
    std::map<std::string, int> key_lines;
  };

  // The path of the node that comes next in the innermost collection.
  std::string next_path() const {
    if (stack_.empty()) return "";
    const Collection& c = stack_.back();
    if (!c.is_map) return c.path + "[" + std::to_string(c.index) + "]";
    if (c.at_key) return c.path;
    return c.path.empty() ? c.key : c.path + "." + c.key;
  }

  // A node has ended in the innermost collection: step to the next position.
  void advance() {
    if (stack_.empty()) return;
    Collection& c = stack_.back();
    if (c.is_map) {
      c.at_key = !c.at_key;
    } else {
      ++c.index;
    }
  }

  void leaf(const YAML::Mark& mark, const std::string* value) {
    if (!stack_.empty() && stack_.back().is_map && stack_.back().at_key) {
      Collection& c = stack_.back();
      c.key = value != nullptr ? *value : "?";
      if (value != nullptr) {
        const auto [it, inserted] = c.key_lines.emplace(*value, line_of(mark));
        if (!inserted) {
          throw InputError(file_, line_of(mark), c.path.empty() ? *value : c.path + "." + *value,
                           "duplicate key (first given at line " + std::to_string(it->second) + ")");
        }
      }
    }
    advance();
  }

  void open(const YAML::Mark&, bool is_map) {
    Collection c;
    c.is_map = is_map;
    c.path = next_path();
    if (!stack_.empty() && stack_.back().is_map && stack_.back().at_key) stack_.back().key = "?";
    stack_.push_back(std::move(c));
  }

  void close() {
    if (!stack_.empty()) stack_.pop_back();
    advance();
  }

  std::string file_;
  std::vector<Collection> stack_;
  int documents_ = 0;
};

}  // namespace

YamlField YamlField::load_file(const std::string& file, size_t max_bytes, const std::string& what) {
  const std::string text = io::read_text_file(file, max_bytes, what);
  if (const int line = line_beyond_flow_depth(text, kMaxFlowDepth); line != 0) {
    throw InputError(file, line, "",
                     "flow collections ([...], {...}) nested deeper than " + std::to_string(kMaxFlowDepth));
  }
  try {
    std::istringstream events_in(text);
    YAML::Parser parser(events_in);
    DuplicateKeyCheck check(file);
    while (parser.HandleNextDocument(check)) {
      if (check.documents() > 1) throw InputError(file, 0, "", "holds more than one YAML document");
    }
    YAML::Node root = YAML::Load(text);
    if (!root.IsMap()) throw InputError(file, 1, "", "expected a mapping at the top level");
    return YamlField(root, file, "");
  } catch (const YAML::ParserException& e) {
    throw InputError(file, e.mark.line + 1, "", "YAML syntax error: " + e.msg);
  }
}

int YamlField::line() const { return line_of(node_.Mark()); }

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

std::string YamlField::key_text(const YAML::Node& key) const {
  if (!key.IsScalar()) {
    throw InputError(file_, line_of(key.Mark()), path_, "keys must be plain names, not lists or mappings");
  }
  return key.Scalar();
}

std::vector<std::string> YamlField::keys() const {
  if (!node_.IsMap()) fail("expected a mapping");
  std::vector<std::string> out;
  for (const auto& kv : node_) out.push_back(key_text(kv.first));
  return out;
}

void YamlField::expect_only_keys(const std::vector<std::string>& allowed) const {
  if (!node_.IsMap()) fail("expected a mapping");
  for (const auto& kv : node_) {
    const std::string key = key_text(kv.first);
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
