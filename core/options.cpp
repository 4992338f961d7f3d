#include "core/options.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace tofguard {

namespace {

// Tracks the dotted key path: sections append ".key", list items "[i]".
class PathVisitor : public NullOptionVisitor {
 public:
  explicit PathVisitor(const std::string& prefix) { parts_.push_back(prefix); }

  void BeginSection(const char* key, bool) override { Push(key); }
  void EndSection() override { parts_.pop_back(); }
  int BeginList(const char* key, int count, int, int, const char*) override {
    Push(key);
    return count;
  }
  void BeginItem(int index) override {
    parts_.push_back(parts_.back() + "[" + std::to_string(index) + "]");
  }
  void EndItem() override { parts_.pop_back(); }
  void EndList() override { parts_.pop_back(); }

 protected:
  std::string PathOf(const char* key) const {
    return parts_.back().empty() ? std::string(key) : parts_.back() + "." + key;
  }

 private:
  void Push(const char* key) { parts_.push_back(PathOf(key)); }
  std::vector<std::string> parts_;
};

std::string Num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Within [min, max], allowing for the rounding of a unit conversion (deg <-> rad).
bool InRange(double v, double min, double max) {
  const double slack = 1e-9 * std::max({1.0, std::fabs(min), std::fabs(max)});
  return v >= min - slack && v <= max + slack;
}

class ValidateVisitor final : public PathVisitor {
 public:
  explicit ValidateVisitor(const std::string& prefix) : PathVisitor(prefix) {}
  const std::string& problem() const { return problem_; }

  void Number(const char* key, double& value, double min, double max, Unit unit,
              const char*) override {
    const double v = unit.to_file(value);
    if (!InRange(v, min, max)) Report(key, "must be in [" + Num(min) + ", " + Num(max) + "]", v);
  }
  void Integer(const char* key, IntRef value, int64_t min, int64_t max, const char*,
               const char*) override {
    const int64_t v = value.get(value.member);
    if (v < min || v > max) {
      Report(key,
             "must be in [" + Num(static_cast<double>(min)) + ", " + Num(static_cast<double>(max)) +
                 "]",
             static_cast<double>(v));
    }
  }
  void Choice(const char* key, EnumRef value, std::span<const char* const> names,
              const char*) override {
    const int v = value.get(value.member);
    if (v < 0 || v >= static_cast<int>(names.size())) Report(key, "is not a known choice", v);
  }
  void ChoiceEach(const char* key, std::span<const EnumRef> values,
                  std::span<const char* const> names, const char* help) override {
    for (const EnumRef& v : values) Choice(key, v, names, help);
  }
  void Rule(bool ok, const char* key, const char* problem) override {
    if (!ok && problem_.empty()) problem_ = PathOf(key) + " " + problem;
  }
  int BeginList(const char* key, int count, int min, int max, const char* help) override {
    if (count < min || count > max) {
      Report(key, "must have " + std::to_string(min) + " to " + std::to_string(max) + " entries",
             count);
    }
    return PathVisitor::BeginList(key, count, min, max, help);
  }

 private:
  void Report(const char* key, const std::string& what, double got) {
    if (problem_.empty()) problem_ = PathOf(key) + " " + what + ", got " + Num(got);
  }

  std::string problem_;
};

class ListVisitor final : public PathVisitor {
 public:
  explicit ListVisitor(const std::string& prefix) : PathVisitor(prefix) {}
  std::vector<OptionField> fields;

  void Number(const char* key, double& value, double min, double max, Unit unit,
              const char* help) override {
    OptionField& f = Add(key, OptionField::Kind::kNumber, min, max, help);
    f.number = &value;
    f.unit = unit;
  }
  void Integer(const char* key, IntRef value, int64_t min, int64_t max, const char*,
               const char* help) override {
    OptionField& f = Add(key, OptionField::Kind::kInteger, static_cast<double>(min),
                         static_cast<double>(max), help);
    f.integer = value;
  }
  void Flag(const char* key, bool& value, const char* help) override {
    Add(key, OptionField::Kind::kFlag, 0, 1, help).flag = &value;
  }
  void Choice(const char* key, EnumRef value, std::span<const char* const> names,
              const char* help) override {
    AddChoice(PathOf(key), value, names, help);
  }
  void ChoiceEach(const char* key, std::span<const EnumRef> values,
                  std::span<const char* const> names, const char* help) override {
    for (size_t i = 0; i < values.size(); ++i) {
      AddChoice(PathOf(key) + "[" + std::to_string(i) + "]", values[i], names, help);
    }
  }
  void Text(const char* key, std::string& value, const char* help) override {
    Add(key, OptionField::Kind::kText, 0, 0, help).text = &value;
  }

 private:
  OptionField& Add(const char* key, OptionField::Kind kind, double min, double max,
                   const char* help) {
    OptionField& f = fields.emplace_back();
    f.key = PathOf(key);
    f.kind = kind;
    f.min = min;
    f.max = max;
    f.help = help;
    return f;
  }
  void AddChoice(std::string key, EnumRef value, std::span<const char* const> names,
                 const char* help) {
    OptionField& f = fields.emplace_back();
    f.key = std::move(key);
    f.kind = OptionField::Kind::kChoice;
    f.choice = value;
    f.names.assign(names.begin(), names.end());
    f.max = static_cast<double>(names.size()) - 1;
    f.help = help;
  }
};

}  // namespace

std::string ValidateDescribed(void (*describe)(void*, OptionVisitor&), void* options,
                              const std::string& prefix) {
  ValidateVisitor v(prefix);
  describe(options, v);
  return v.problem();
}

std::vector<OptionField> ListDescribed(void (*describe)(void*, OptionVisitor&), void* options,
                                       const std::string& prefix) {
  ListVisitor v(prefix);
  describe(options, v);
  return std::move(v.fields);
}

double OptionField::Get() const {
  switch (kind) {
    case Kind::kNumber:
      return unit.to_file(*number);
    case Kind::kInteger:
      return static_cast<double>(integer.get(integer.member));
    case Kind::kFlag:
      return *flag ? 1.0 : 0.0;
    case Kind::kChoice:
      return choice.get(choice.member);
    case Kind::kText:
      return 0.0;
  }
  return 0.0;
}

void OptionField::Set(double file_value) const {
  switch (kind) {
    case Kind::kNumber:
      *number = unit.to_member(file_value);
      break;
    case Kind::kInteger:
      integer.set(integer.member, std::llround(file_value));
      break;
    case Kind::kFlag:
      *flag = file_value != 0.0;
      break;
    case Kind::kChoice:
      choice.set(choice.member, static_cast<int>(std::lround(file_value)));
      break;
    case Kind::kText:
      break;
  }
}

bool OptionField::Equals(const OptionField& other) const {
  switch (kind) {
    case Kind::kNumber:
      return *number == *other.number;
    case Kind::kInteger:
      return integer.get(integer.member) == other.integer.get(other.integer.member);
    case Kind::kFlag:
      return *flag == *other.flag;
    case Kind::kChoice:
      return choice.get(choice.member) == other.choice.get(other.choice.member);
    case Kind::kText:
      return *text == *other.text;
  }
  return true;
}

void OptionField::CopyFrom(const OptionField& other) const {
  switch (kind) {
    case Kind::kNumber:
      *number = *other.number;
      break;
    case Kind::kInteger:
      integer.set(integer.member, other.integer.get(other.integer.member));
      break;
    case Kind::kFlag:
      *flag = *other.flag;
      break;
    case Kind::kChoice:
      choice.set(choice.member, other.choice.get(other.choice.member));
      break;
    case Kind::kText:
      *text = *other.text;
      break;
  }
}

}  // namespace tofguard
