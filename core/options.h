// Options declared once. Each options struct has `void Describe(OptionVisitor& v)` that names
// every field once: its key, the member, its range and unit, and one line of help. Visitors
// built on it read YAML (robot/option_yaml.h), write it, validate, list the fields for the
// monitor's controls and compare two structs, so the key, range and help exist in one place.
//
// Ranges are inclusive and in the file's unit (degrees for a _deg key even when the member is
// in radians). Rules across fields (a kernel must be odd, min <= max) go through Rule().
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

namespace tofguard {

// How a member relates to its value in a file: file = to_file(member), member = to_member(file).
struct Unit {
  const char* name;  // "m", "deg", "us": for help and the monitor; "" for none
  double (*to_file)(double);
  double (*to_member)(double);
};

namespace unit {
inline constexpr double Same(double v) { return v; }
inline constexpr Unit kNone{"", Same, Same};
inline constexpr Unit kMetres{"m", Same, Same};
inline constexpr Unit kSeconds{"s", Same, Same};
inline constexpr Unit kPixels{"px", Same, Same};
inline constexpr Unit kDegrees{"deg", Same, Same};
inline constexpr Unit kHertz{"Hz", Same, Same};
inline constexpr Unit kMps2{"m/s^2", Same, Same};
// Member in radians, file in degrees.
inline constexpr Unit kRadAsDeg{"deg", [](double v) { return v * 180.0 / 3.14159265358979323846; },
                                [](double v) { return v * 3.14159265358979323846 / 180.0; }};
// Member in seconds, file in microseconds or milliseconds.
inline constexpr Unit kSecAsUs{"us", [](double v) { return v * 1e6; },
                               [](double v) { return v * 1e-6; }};
inline constexpr Unit kSecAsMs{"ms", [](double v) { return v * 1e3; },
                               [](double v) { return v * 1e-3; }};
// Member in hertz, file in megahertz.
inline constexpr Unit kHzAsMHz{"MHz", [](double v) { return v * 1e-6; },
                               [](double v) { return v * 1e6; }};
}  // namespace unit

// An integer member of any width, seen as int64.
struct IntRef {
  void* member;
  int64_t (*get)(const void*);
  void (*set)(void*, int64_t);

  template <typename I>
  static IntRef Of(I& value) {
    static_assert(std::is_integral_v<I>);
    return {&value, [](const void* p) { return static_cast<int64_t>(*static_cast<const I*>(p)); },
            [](void* p, int64_t v) { *static_cast<I*>(p) = static_cast<I>(v); }};
  }
};

// An enum member whose values are 0 .. names - 1, seen as its index.
struct EnumRef {
  void* member;
  int (*get)(const void*);
  void (*set)(void*, int);

  template <typename E>
  static EnumRef Of(E& value) {
    static_assert(std::is_enum_v<E>);
    return {&value, [](const void* p) { return static_cast<int>(*static_cast<const E*>(p)); },
            [](void* p, int v) { *static_cast<E*>(p) = static_cast<E>(v); }};
  }
};

class OptionVisitor {
 public:
  virtual ~OptionVisitor() = default;

  virtual void Number(const char* key, double& value, double min, double max, Unit unit,
                      const char* help) = 0;
  virtual void Integer(const char* key, IntRef value, int64_t min, int64_t max, const char* unit,
                       const char* help) = 0;
  virtual void Flag(const char* key, bool& value, const char* help) = 0;
  virtual void Choice(const char* key, EnumRef value, std::span<const char* const> names,
                      const char* help) = 0;
  // One choice per item of a list (per camera): one name for all, or a list of one each.
  virtual void ChoiceEach(const char* key, std::span<const EnumRef> values,
                          std::span<const char* const> names, const char* help) = 0;
  virtual void Text(const char* key, std::string& value, const char* help) = 0;
  // The next field or section must be present in a file.
  virtual void Required(const char* key) { (void)key; }
  // A rule across fields: when !ok, `problem` is reported at `key` of this section.
  virtual void Rule(bool ok, const char* key, const char* problem) = 0;
  // Nested mapping; `compact` asks a writer for one line.
  virtual void BeginSection(const char* key, bool compact) = 0;
  virtual void EndSection() = 0;
  // A list of mappings: returns how many items to describe (a reader's count from the file,
  // checked against [min, max]; the others `count`). Then BeginItem/EndItem around each.
  virtual int BeginList(const char* key, int count, int min, int max, const char* help) = 0;
  virtual void BeginItem(int index) = 0;
  virtual void EndItem() = 0;
  virtual void EndList() = 0;

  template <typename I>
  void Int(const char* key, I& value, int64_t min, int64_t max, const char* unit,
           const char* help) {
    Integer(key, IntRef::Of(value), min, max, unit, help);
  }
  template <typename E, size_t N>
  void Enum(const char* key, E& value, const char* const (&names)[N], const char* help) {
    Choice(key, EnumRef::Of(value), std::span<const char* const>(names, N), help);
  }
  template <typename Enums, size_t N>
  void EnumEach(const char* key, Enums& values, const char* const (&names)[N], const char* help) {
    std::vector<EnumRef> refs;
    for (auto& v : values) refs.push_back(EnumRef::Of(v));
    ChoiceEach(key, refs, std::span<const char* const>(names, N), help);
  }
  template <typename T>
  void Section(const char* key, T& options, bool compact = false) {
    BeginSection(key, compact);
    options.Describe(*this);
    EndSection();
  }
  // A list of options structs, resized to the count BeginList gives.
  template <typename T>
  void List(const char* key, std::vector<T>& items, int min, int max, const char* help) {
    const int n = BeginList(key, static_cast<int>(items.size()), min, max, help);
    items.resize(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
      BeginItem(i);
      items[static_cast<size_t>(i)].Describe(*this);
      EndItem();
    }
    EndList();
  }
};

// A visitor that ignores everything; visitors override what they need.
class NullOptionVisitor : public OptionVisitor {
 public:
  void Number(const char*, double&, double, double, Unit, const char*) override {}
  void Integer(const char*, IntRef, int64_t, int64_t, const char*, const char*) override {}
  void Flag(const char*, bool&, const char*) override {}
  void Choice(const char*, EnumRef, std::span<const char* const>, const char*) override {}
  void ChoiceEach(const char*, std::span<const EnumRef>, std::span<const char* const>,
                  const char*) override {}
  void Text(const char*, std::string&, const char*) override {}
  void Rule(bool, const char*, const char*) override {}
  void BeginSection(const char*, bool) override {}
  void EndSection() override {}
  int BeginList(const char*, int count, int, int, const char*) override { return count; }
  void BeginItem(int) override {}
  void EndItem() override {}
  void EndList() override {}
};

// The first problem with `options` ("prefix.key must be in [min, max] unit, got v"), or "".
// Values converted from the file's unit may pass a bound by rounding; that is allowed.
std::string ValidateDescribed(void (*describe)(void*, OptionVisitor&), void* options,
                              const std::string& prefix);
template <typename T>
std::string ValidateOptions(const T& options, const std::string& prefix) {
  // The validator only reads, so describing a const struct through a non-const view is safe.
  return ValidateDescribed([](void* o, OptionVisitor& v) { static_cast<T*>(o)->Describe(v); },
                           const_cast<T*>(&options), prefix);
}

// One described field, flattened: its dotted key ("floor.ransac.max_iterations",
// "floor.method[1]"), what it is and where it lives. What the monitor draws and compares.
struct OptionField {
  enum class Kind { kNumber, kInteger, kFlag, kChoice, kText };
  std::string key;
  Kind kind = Kind::kNumber;
  double* number = nullptr;
  IntRef integer{};
  bool* flag = nullptr;
  EnumRef choice{};
  std::string* text = nullptr;
  std::vector<const char*> names;  // kChoice
  double min = 0.0;                // in the file's unit
  double max = 0.0;
  Unit unit = unit::kNone;
  const char* help = "";

  // The value in the file's unit (numbers, integers, flags 0/1, choices as index).
  double Get() const;
  void Set(double file_value) const;
  // Same value as `other` (same key in another struct), compared exactly.
  bool Equals(const OptionField& other) const;
  void CopyFrom(const OptionField& other) const;
};

std::vector<OptionField> ListDescribed(void (*describe)(void*, OptionVisitor&), void* options,
                                       const std::string& prefix);
template <typename T>
std::vector<OptionField> ListOptions(T& options, const std::string& prefix = "") {
  return ListDescribed([](void* o, OptionVisitor& v) { static_cast<T*>(o)->Describe(v); }, &options,
                       prefix);
}

}  // namespace tofguard
