#include "robot/option_yaml.h"

#include <algorithm>
#include <cstdio>
#include <vector>

namespace tofguard::robot {

namespace {

class ReadVisitor final : public OptionVisitor {
 public:
  explicit ReadVisitor(YamlMap map) { frames_.push_back({std::move(map), {}, false}); }
  void Finish() { Close(); }

  void Number(const char* key, double& value, double min, double max, Unit unit,
              const char*) override {
    if (Absent(key)) return;
    value = unit.to_member(Top().Double(key, 0.0, min, max));
  }
  void Integer(const char* key, IntRef value, int64_t min, int64_t max, const char*,
               const char*) override {
    if (Absent(key)) return;
    value.set(value.member, Top().Int(key, 0, static_cast<int>(min), static_cast<int>(max)));
  }
  void Flag(const char* key, bool& value, const char*) override {
    if (!Absent(key)) value = Top().Bool(key, value);
  }
  void Choice(const char* key, EnumRef value, std::span<const char* const> names,
              const char*) override {
    if (Absent(key)) return;
    value.set(value.member, IndexOf(key, Top().String(key, ""), names));
  }
  void ChoiceEach(const char* key, std::span<const EnumRef> values,
                  std::span<const char* const> names, const char*) override {
    if (Absent(key)) return;
    const YAML::Node node = Top().Raw(key);
    std::vector<std::string> given;
    if (node.IsSequence()) {
      if (node.size() != values.size()) {
        Top().Fail(key, "expected one name or a list of " + std::to_string(values.size()) +
                            " (one per camera), got " + std::to_string(node.size()));
      }
      for (const auto& item : node) given.push_back(item.IsScalar() ? item.Scalar() : "");
    } else {
      given.assign(values.size(), node.IsScalar() ? node.Scalar() : "");
    }
    for (size_t i = 0; i < values.size(); ++i) {
      values[i].set(values[i].member, IndexOf(key, given[i], names));
    }
  }
  void Text(const char* key, std::string& value, const char*) override {
    if (!Absent(key)) value = Top().String(key, value);
  }
  void Required(const char* key) override { required_ = key; }
  void Rule(bool ok, const char* key, const char* problem) override {
    if (!ok) Top().Fail(key, problem);
  }
  void BeginSection(const char* key, bool) override {
    const bool absent = Absent(key);
    frames_.push_back({Top().Map(key), {}, absent || frames_.back().absent});
  }
  void EndSection() override { Close(); }
  int BeginList(const char* key, int, int min, int max, const char*) override {
    Absent(key);
    items_.push_back(Top().MapList(key));
    const int n = static_cast<int>(items_.back().size());
    if (n < min || n > max) {
      // Reported when the mapping closes, after its unknown keys (a misspelled list's name).
      const std::string range =
          min == max ? std::to_string(min) : std::to_string(min) + " to " + std::to_string(max);
      frames_.back().deferred.push_back(
          {key, "expected a list of " + range + " entries, got " + std::to_string(n)});
      if (n > max) items_.back().erase(items_.back().begin() + max, items_.back().end());
    }
    return static_cast<int>(items_.back().size());
  }
  void BeginItem(int index) override {
    frames_.push_back({items_.back()[static_cast<size_t>(index)], {}, frames_.back().absent});
  }
  void EndItem() override { Close(); }
  void EndList() override { items_.pop_back(); }

 private:
  struct Frame {
    YamlMap map;
    // Problems reported after the unknown keys: missing required keys, a list's length.
    std::vector<std::pair<std::string, std::string>> deferred;
    bool absent;  // a required section that is missing: its keys are too
  };
  YamlMap& Top() { return frames_.back().map; }

  // Whether `key` is absent; a required one is noted as missing.
  bool Absent(const char* key) {
    const bool required = required_ != nullptr && std::string(required_) == key;
    required_ = nullptr;
    if (Top().Has(key)) return false;
    if (required && !frames_.back().absent) {
      frames_.back().deferred.push_back({key, "missing required key"});
    }
    return true;
  }
  void Close() {
    Frame& f = frames_.back();
    f.map.Finish();
    if (!f.deferred.empty()) f.map.Fail(f.deferred.front().first, f.deferred.front().second);
    frames_.pop_back();
  }
  int IndexOf(const char* key, const std::string& name, std::span<const char* const> names) {
    for (size_t i = 0; i < names.size(); ++i) {
      if (name == names[i]) return static_cast<int>(i);
    }
    std::string list;
    for (const char* n : names) list += (list.empty() ? "" : ", ") + std::string(n);
    Top().Fail(key, "'" + name + "' is not one of: " + list);
  }

  std::vector<Frame> frames_;
  std::vector<std::vector<YamlMap>> items_;
  const char* required_ = nullptr;
};

// 12 significant digits: a value written in a file with up to 12 digits comes back to the same
// double after the unit conversions (deg <-> rad, us <-> s), and 0.18 prints as 0.18.
std::string Number12(double v) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.12g", v);
  return text;
}

class WriteVisitor final : public OptionVisitor {
 public:
  WriteVisitor(bool comments, YAML::Emitter* out) : comments_(comments), out_(*out) {}

  void Number(const char* key, double& value, double min, double max, Unit unit,
              const char* help) override {
    out_ << YAML::Key << key << YAML::Value << Number12(unit.to_file(value));
    char range[64];
    std::snprintf(range, sizeof(range), "[%.12g, %.12g]", min, max);
    Comment(unit.name, range, help);
  }
  void Integer(const char* key, IntRef value, int64_t min, int64_t max, const char* unit,
               const char* help) override {
    out_ << YAML::Key << key << YAML::Value << value.get(value.member);
    char range[64];
    std::snprintf(range, sizeof(range), "[%lld, %lld]", static_cast<long long>(min),
                  static_cast<long long>(max));
    Comment(unit, range, help);
  }
  void Flag(const char* key, bool& value, const char* help) override {
    out_ << YAML::Key << key << YAML::Value << value;
    Comment("", "", help);
  }
  void Choice(const char* key, EnumRef value, std::span<const char* const> names,
              const char* help) override {
    out_ << YAML::Key << key << YAML::Value << names[static_cast<size_t>(value.get(value.member))];
    Comment("", Names(names), help);
  }
  void ChoiceEach(const char* key, std::span<const EnumRef> values,
                  std::span<const char* const> names, const char* help) override {
    auto name = [&](const EnumRef& v) { return names[static_cast<size_t>(v.get(v.member))]; };
    out_ << YAML::Key << key << YAML::Value;
    const bool same = std::all_of(values.begin(), values.end(),
                                  [&](const EnumRef& v) { return name(v) == name(values[0]); });
    if (same && !values.empty()) {
      out_ << name(values[0]);
    } else {
      out_ << YAML::Flow << YAML::BeginSeq;
      for (const EnumRef& v : values) out_ << name(v);
      out_ << YAML::EndSeq;
    }
    Comment("", Names(names), help);
  }
  void Text(const char* key, std::string& value, const char* help) override {
    out_ << YAML::Key << key << YAML::Value;
    if (value.empty()) out_ << YAML::DoubleQuoted;
    out_ << value;
    Comment("", "", help);
  }
  void Rule(bool, const char*, const char*) override {}
  void BeginSection(const char* key, bool compact) override {
    out_ << YAML::Key << key << YAML::Value;
    if (compact) out_ << YAML::Flow;
    out_ << YAML::BeginMap;
    compact_.push_back(compact || (!compact_.empty() && compact_.back()));
  }
  void EndSection() override {
    out_ << YAML::EndMap;
    compact_.pop_back();
  }
  int BeginList(const char* key, int count, int, int, const char*) override {
    out_ << YAML::Key << key << YAML::Value << YAML::BeginSeq;
    return count;
  }
  void BeginItem(int) override {
    out_ << YAML::BeginMap;
    compact_.push_back(false);
  }
  void EndItem() override {
    out_ << YAML::EndMap;
    compact_.pop_back();
  }
  void EndList() override { out_ << YAML::EndSeq; }

 private:
  static std::string Names(std::span<const char* const> names) {
    std::string s;
    for (const char* n : names) {
      if (!s.empty()) s.append(" | ");
      s.append(n);
    }
    return s;
  }
  void Comment(const char* unit, const std::string& range, const char* help) {
    if (!comments_ || (!compact_.empty() && compact_.back())) return;
    std::string text = range;
    if (unit[0] != '\0') {
      if (!text.empty()) text.append(" ");
      text.append(unit);
    }
    if (help[0] != '\0') {
      if (!text.empty()) text.append(": ");
      text.append(help);
    }
    if (!text.empty()) out_ << YAML::Comment(text);
  }

  bool comments_;
  YAML::Emitter& out_;
  std::vector<bool> compact_;
};

}  // namespace

void ReadDescribed(void (*describe)(void*, OptionVisitor&), void* options, YamlMap map) {
  ReadVisitor v(std::move(map));
  describe(options, v);
  v.Finish();
}

void WriteDescribed(void (*describe)(void*, OptionVisitor&), void* options, bool comments,
                    YAML::Emitter* out) {
  WriteVisitor v(comments, out);
  describe(options, v);
}

}  // namespace tofguard::robot
