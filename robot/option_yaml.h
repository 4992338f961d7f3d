// Options described once (core/options.h), read from and written to YAML.
#pragma once

#include <string>

#include <yaml-cpp/yaml.h>

#include "core/options.h"
#include "core/yaml_reader.h"

namespace tofguard::robot {

// Reads the fields `describe` names from `map`: absent keys keep their value, present ones are
// checked against their range and rules; unknown keys, then missing required ones, are
// ConfigErrors naming file:line: key.
void ReadDescribed(void (*describe)(void*, OptionVisitor&), void* options, YamlMap map);
template <typename T>
void ReadOptions(YamlMap map, T* options) {
  ReadDescribed([](void* o, OptionVisitor& v) { static_cast<T*>(o)->Describe(v); }, options,
                std::move(map));
}

// Writes the fields into `out`, which must be inside a mapping; every value, with its unit,
// range and help as a comment (`comments`).
void WriteDescribed(void (*describe)(void*, OptionVisitor&), void* options, bool comments,
                    YAML::Emitter* out);
template <typename T>
void WriteOptions(const T& options, bool comments, YAML::Emitter* out) {
  // The writer only reads the fields.
  WriteDescribed([](void* o, OptionVisitor& v) { static_cast<T*>(o)->Describe(v); },
                 const_cast<T*>(&options), comments, out);
}

}  // namespace tofguard::robot
