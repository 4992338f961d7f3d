#include "core/yaml_reader.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <sstream>
#include <utility>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

namespace tofguard {

std::string ReadTextFile(const std::string& path, size_t max_bytes) {
  // Opened without blocking and checked to be a regular file before a byte is read: a FIFO
  // would block open() until a writer comes, a directory or a device never ends.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) throw ConfigError(path + ": cannot open file: " + std::strerror(errno));
  struct stat st {};
  std::string text;
  std::string problem;
  if (::fstat(fd, &st) != 0) {
    problem = std::string("cannot stat: ") + std::strerror(errno);
  } else if (!S_ISREG(st.st_mode)) {
    problem = S_ISDIR(st.st_mode) ? "a directory, not a file" : "not a regular file";
  } else if (static_cast<uint64_t>(st.st_size) > max_bytes) {
    problem = std::to_string(st.st_size) + " bytes, more than the " + std::to_string(max_bytes) +
              " this file may have";
  } else {
    text.resize(static_cast<size_t>(st.st_size));
    size_t done = 0;
    while (done < text.size()) {
      const ssize_t n = ::read(fd, text.data() + done, text.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        problem = n < 0 ? std::string("read error: ") + std::strerror(errno)
                        : std::string("file shrank while read");
        break;
      }
      done += static_cast<size_t>(n);
    }
  }
  ::close(fd);
  if (!problem.empty()) throw ConfigError(path + ": " + problem);
  return text;
}

namespace {

// Counts a document's values and nesting depth from the parser's events, without building the
// tree: yaml-cpp's tree takes some 500 bytes a value, so a small file of short list entries
// could otherwise ask for gigabytes before any key is checked.
class NodeCounter final : public YAML::EventHandler {
 public:
  NodeCounter(const YamlLimits& limits, std::string source)
      : limits_(limits), source_(std::move(source)) {}
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { Count(mark); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { Count(mark); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                const std::string&) override {
    Count(mark);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    Open(mark);
  }
  void OnSequenceEnd() override { --depth_; }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    Open(mark);
  }
  void OnMapEnd() override { --depth_; }

 private:
  void Count(const YAML::Mark& mark) {
    if (++nodes_ > limits_.max_nodes) {
      throw ConfigError(source_ + ":" + std::to_string(mark.line + 1) + ": more than " +
                        std::to_string(limits_.max_nodes) + " YAML values, more than this " +
                        "file may have");
    }
  }
  void Open(const YAML::Mark& mark) {
    Count(mark);
    if (++depth_ > limits_.max_depth) {
      throw ConfigError(source_ + ":" + std::to_string(mark.line + 1) + ": nested deeper than " +
                        std::to_string(limits_.max_depth) + " levels");
    }
  }
  const YamlLimits limits_;
  const std::string source_;
  size_t nodes_ = 0;
  int depth_ = 0;
};

}  // namespace

YAML::Node ParseYaml(const std::string& text, const std::string& source, const YamlLimits& limits) {
  try {
    {
      std::istringstream in(text);
      YAML::Parser parser(in);
      NodeCounter counter(limits, source);
      while (parser.HandleNextDocument(counter)) {
      }
    }
    YAML::Node node = YAML::Load(text);
    if (node.IsNull()) node = YAML::Node(YAML::NodeType::Map);
    if (!node.IsMap()) throw ConfigError(source + ":1: the document must be a mapping of keys");
    return node;
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ":" + std::to_string(e.mark.line + 1) +
                      ": YAML syntax error: " + e.msg);
  }
}

YAML::Node LoadYamlFile(const std::string& path, size_t max_bytes, const YamlLimits& limits) {
  return ParseYaml(ReadTextFile(path, max_bytes), path, limits);
}

YamlMap::YamlMap(const YAML::Node& node, std::string source, std::string path)
    : node_(node), source_(std::move(source)), path_(std::move(path)) {
  if (node_ && !node_.IsNull() && !node_.IsMap()) Fail("", "expected a mapping of keys");
  // yaml-cpp keeps the first of two equal keys and ignores the second: refuse them instead.
  if (node_ && node_.IsMap()) {
    std::set<std::string> keys;
    for (const auto& kv : node_) {
      if (!keys.insert(kv.first.Scalar()).second) Fail(kv.first.Scalar(), "duplicate key");
    }
  }
}

std::string YamlMap::KeyPath(const std::string& key) const {
  if (key.empty()) return path_.empty() ? "(top level)" : path_;
  return path_.empty() ? key : path_ + "." + key;
}

int YamlMap::LineOf(const YAML::Node& node) const {
  const YAML::Mark mark = node.Mark();
  return mark.is_null() ? 0 : mark.line + 1;
}

void YamlMap::Fail(const std::string& key, const std::string& problem) const {
  int line = 0;
  if (node_ && node_.IsMap()) {
    line = LineOf(node_);
    if (!key.empty()) {
      for (const auto& kv : node_) {
        if (kv.first.Scalar() == key) line = LineOf(kv.first);
      }
    }
  }
  std::string where = source_;
  if (line > 0) where += ":" + std::to_string(line);
  throw ConfigError(where + ": " + KeyPath(key) + ": " + problem);
}

bool YamlMap::Has(const std::string& key) const {
  return node_ && node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

YAML::Node YamlMap::Value(const std::string& key) {
  read_.push_back(key);
  if (!node_ || !node_.IsMap()) return YAML::Node();
  return node_[key];
}

namespace {

bool ParseDouble(const YAML::Node& n, double* out) {
  if (!n.IsScalar()) return false;
  const std::string& s = n.Scalar();
  if (s == ".inf" || s == "inf") {
    *out = INFINITY;
    return true;
  }
  // Decimal only, the whole scalar: std::stod would also take hex (0xA as 10) and leading blanks.
  const char* first = s.data() + (!s.empty() && s[0] == '+' ? 1 : 0);
  const char* last = s.data() + s.size();
  const auto [end, ec] = std::from_chars(first, last, *out, std::chars_format::general);
  return first != last && ec == std::errc() && end == last;
}

std::string Describe(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "nothing";
}

std::string Num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

double YamlMap::Double(const std::string& key, double fallback, double min, double max) {
  const YAML::Node n = Value(key);
  if (!n.IsDefined() || n.IsNull()) return fallback;
  double v = 0.0;
  if (!ParseDouble(n, &v)) Fail(key, "expected a number, got " + Describe(n));
  if (!(v >= min && v <= max)) {
    Fail(key, "value " + Num(v) + " is out of range [" + Num(min) + ", " + Num(max) + "]");
  }
  return v;
}

double YamlMap::RequiredDouble(const std::string& key, double min, double max) {
  if (!Has(key)) Fail(key, "missing required key");
  return Double(key, 0.0, min, max);
}

int YamlMap::Int(const std::string& key, int fallback, int min, int max) {
  const YAML::Node n = Value(key);
  if (!n.IsDefined() || n.IsNull()) return fallback;
  double v = 0.0;
  if (!ParseDouble(n, &v) || v != std::floor(v)) {
    Fail(key, "expected an integer, got " + Describe(n));
  }
  if (!(v >= min && v <= max)) {
    Fail(key, "value " + Num(v) + " is out of range [" + Num(min) + ", " + Num(max) + "]");
  }
  return static_cast<int>(v);
}

bool YamlMap::Bool(const std::string& key, bool fallback) {
  const YAML::Node n = Value(key);
  if (!n.IsDefined() || n.IsNull()) return fallback;
  if (n.IsScalar()) {
    const std::string& s = n.Scalar();
    if (s == "true" || s == "yes" || s == "on") return true;
    if (s == "false" || s == "no" || s == "off") return false;
  }
  Fail(key, "expected true or false, got " + Describe(n));
}

std::string YamlMap::String(const std::string& key, const std::string& fallback) {
  const YAML::Node n = Value(key);
  if (!n.IsDefined() || n.IsNull()) return fallback;
  if (!n.IsScalar()) Fail(key, "expected a string, got " + Describe(n));
  return n.Scalar();
}

std::string YamlMap::Choice(const std::string& key, const std::string& fallback,
                            const std::vector<std::string>& allowed) {
  const std::string s = String(key, fallback);
  if (std::find(allowed.begin(), allowed.end(), s) == allowed.end()) {
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    Fail(key, "'" + s + "' is not one of: " + list);
  }
  return s;
}

double YamlMap::AngleDeg(const std::string& key, double fallback_rad, double min_deg,
                         double max_deg) {
  return Double(key, fallback_rad * 180.0 / M_PI, min_deg, max_deg) * M_PI / 180.0;
}

std::vector<double> YamlMap::Doubles(const std::string& key, size_t count, double min, double max) {
  const YAML::Node n = Value(key);
  if (!n.IsDefined() || n.IsNull()) Fail(key, "missing required key");
  if (!n.IsSequence() || n.size() != count) {
    Fail(key, "expected a list of " + std::to_string(count) + " numbers, got " + Describe(n));
  }
  std::vector<double> out;
  for (const auto& item : n) {
    double v = 0.0;
    if (!ParseDouble(item, &v)) Fail(key, "expected a number, got " + Describe(item));
    if (!(v >= min && v <= max)) {
      Fail(key, "value " + Num(v) + " is out of range [" + Num(min) + ", " + Num(max) + "]");
    }
    out.push_back(v);
  }
  return out;
}

void YamlMap::FloatRows(const std::string& key, int rows, int cols, double min, double max,
                        std::vector<float>* out) {
  const YAML::Node n = Value(key);
  if (!n.IsDefined() || n.IsNull()) Fail(key, "missing required key");
  if (!n.IsSequence() || static_cast<int>(n.size()) != rows) {
    Fail(key, "expected a list of " + std::to_string(rows) + " rows, got " +
                  (n.IsSequence() ? std::to_string(n.size()) : Describe(n)));
  }
  out->clear();
  out->reserve(static_cast<size_t>(rows) * cols);
  for (int r = 0; r < rows; ++r) {
    const YAML::Node row = n[r];
    const std::string where =
        "row " + std::to_string(r) + " (line " + std::to_string(row.Mark().line + 1) + "): ";
    if (!row.IsSequence() || static_cast<int>(row.size()) != cols) {
      Fail(key, where + "expected " + std::to_string(cols) + " numbers, got " +
                    (row.IsSequence() ? std::to_string(row.size()) : Describe(row)));
    }
    for (int c = 0; c < cols; ++c) {
      const YAML::Node item = row[c];
      if (item.IsScalar() && (item.Scalar() == ".nan" || item.Scalar() == "nan")) {
        out->push_back(std::numeric_limits<float>::quiet_NaN());
        continue;
      }
      double v = 0.0;
      if (!ParseDouble(item, &v) || !(v >= min && v <= max)) {
        Fail(key, where + "column " + std::to_string(c) + ": expected a number in [" + Num(min) +
                      ", " + Num(max) + "] or .nan, got " + Describe(item));
      }
      out->push_back(static_cast<float>(v));
    }
  }
}

YAML::Node YamlMap::Raw(const std::string& key) { return Value(key); }

YamlMap YamlMap::Map(const std::string& key) {
  const YAML::Node n = Value(key);
  if (n.IsDefined() && !n.IsNull() && !n.IsMap()) {
    Fail(key, "expected a mapping of keys, got " + Describe(n));
  }
  return YamlMap(n.IsDefined() ? n : YAML::Node(), source_, KeyPath(key));
}

std::vector<YamlMap> YamlMap::MapList(const std::string& key) {
  const YAML::Node n = Value(key);
  std::vector<YamlMap> out;
  if (!n.IsDefined() || n.IsNull()) return out;
  if (!n.IsSequence()) Fail(key, "expected a list, got " + Describe(n));
  for (size_t i = 0; i < n.size(); ++i) {
    const std::string path = KeyPath(key) + "[" + std::to_string(i) + "]";
    if (!n[i].IsMap()) {
      YamlMap(YAML::Node(), source_, path).Fail("", "expected a mapping of keys");
    }
    out.emplace_back(n[i], source_, path);
  }
  return out;
}

void YamlMap::RejectUnknown(const std::vector<std::string>& known) const {
  if (!node_ || !node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    if (std::find(known.begin(), known.end(), key) == known.end()) Fail(key, "unknown key");
  }
}

void YamlMap::Finish() const {
  if (!node_ || !node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    if (std::find(read_.begin(), read_.end(), key) == read_.end()) {
      Fail(key, "unknown key");
    }
  }
}

}  // namespace tofguard
