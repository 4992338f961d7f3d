#include "app/command_line.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <sstream>

namespace tofguard::app {

namespace {

// The part of CLI11's type name before the validators' descriptions ("UINT:UINT in [1 - 9]").
std::string BaseTypeName(const CLI::Option* option, std::vector<std::string>* validators) {
  const std::string full = option->get_type_name();
  size_t at = full.find(':');
  const std::string base = full.substr(0, at);
  while (at != std::string::npos) {
    const size_t next = full.find(':', at + 1);
    validators->push_back(full.substr(at + 1, next == std::string::npos ? next : next - at - 1));
    at = next;
  }
  return base;
}

bool IsWholeNumberType(const std::string& base) { return base == "UINT" || base == "INT"; }

// "[64x48,224x172]" (a vector's default) as "64x48 224x172".
std::string DefaultInWords(std::string text) {
  if (text.size() >= 2 && text.front() == '[' && text.back() == ']') {
    text = text.substr(1, text.size() - 2);
    std::replace(text.begin(), text.end(), ',', ' ');
  }
  return text;
}

}  // namespace

HelpFormatter::HelpFormatter() { column_width(34); }

std::string HelpFormatter::make_option(const CLI::Option* option, bool positional) const {
  constexpr size_t kWidth = 100;
  const std::string left = "  " + make_option_name(option, positional) + make_option_opts(option);
  const std::string indent(column_width_, ' ');
  std::string out = left;
  size_t column = left.size();
  if (column >= column_width_) {
    out += "\n" + indent;
  } else {
    out += std::string(column_width_ - column, ' ');
  }
  column = column_width_;
  std::istringstream words(make_option_desc(option));
  std::string word;
  bool first = true;
  while (words >> word) {
    if (!first && column + 1 + word.size() > kWidth) {
      out += "\n" + indent;
      column = column_width_;
      first = true;
    }
    if (!first) {
      out += ' ';
      ++column;
    }
    out += word;
    column += word.size();
    first = false;
  }
  return out + "\n";
}

std::string HelpFormatter::make_option_name(const CLI::Option* option, bool positional) const {
  if (positional) return option->get_name(true, false);
  std::string names;
  for (const std::string& s : option->get_snames()) names += (names.empty() ? "-" : ", -") + s;
  if (!option->get_lnames().empty()) {
    names += (names.empty() ? "--" : ", --") + option->get_lnames().front();
  }
  return names;
}

std::string HelpFormatter::make_option_opts(const CLI::Option* option) const {
  if (option->get_type_size() == 0) return "";  // a flag
  std::string opts = " " + Metavariable(option);
  if (option->get_expected_max() >= CLI::detail::expected_max_vector_size) opts += " ...";
  return opts;
}

std::string HelpFormatter::make_option_desc(const CLI::Option* option) const {
  std::string desc = option->get_description();
  if (option->get_type_size() != 0 && !option->get_default_str().empty()) {
    desc += " (default " + DefaultInWords(option->get_default_str()) + ")";
  }
  if (option->get_required()) desc += " (required)";
  return desc;
}

std::string Metavariable(const CLI::Option* option) {
  std::vector<std::string> validators;
  const std::string base = BaseTypeName(option, &validators);
  if (IsWholeNumberType(base)) return "N";
  if (base == "FLOAT") return "X";
  if (base != "TEXT") return base;  // named where the option is made
  for (const std::string& v : validators) {
    if (v == "FILE" || v == "DIR") return v;
    if (v.size() > 2 && v.front() == '{' && v.back() == '}') {
      std::string choices = v.substr(1, v.size() - 2);
      std::replace(choices.begin(), choices.end(), ',', '|');
      return choices;
    }
  }
  return "VALUE";
}

namespace {

// [+-]?[0-9]+
bool IsWholeNumber(const std::string& s) {
  const size_t start = !s.empty() && (s[0] == '+' || s[0] == '-') ? 1 : 0;
  return s.size() > start && std::all_of(s.begin() + static_cast<std::ptrdiff_t>(start), s.end(),
                                         [](char c) { return c >= '0' && c <= '9'; });
}

// [+-]?([0-9]+[.]?[0-9]*|[.][0-9]+)([eE][+-]?[0-9]+)?: decimal, no inf or nan.
bool IsDecimalNumber(const std::string& s) {
  size_t i = !s.empty() && (s[0] == '+' || s[0] == '-') ? 1 : 0;
  auto digits = [&] {
    const size_t from = i;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i;
    return i - from;
  };
  size_t mantissa = digits();
  if (i < s.size() && s[i] == '.') {
    ++i;
    mantissa += digits();
  }
  if (mantissa == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    if (digits() == 0) return false;
  }
  return i == s.size();
}

}  // namespace

void FinishCommandLine(CLI::App* app) {
  app->formatter(std::make_shared<HelpFormatter>());
  for (CLI::Option* option : app->get_options([](CLI::Option*) { return true; })) {
    if (option->get_type_size() == 0) continue;
    std::vector<std::string> validators;
    const std::string base = BaseTypeName(option, &validators);
    if (IsWholeNumberType(base)) {
      const bool negative_allowed = base == "INT";
      option->transform(CLI::Validator(
          [negative_allowed](std::string& value) -> std::string {
            if (!IsWholeNumber(value)) return "'" + value + "' is not a whole number";
            if (!negative_allowed && value.front() == '-') return "'" + value + "' is negative";
            return "";
          },
          ""));
    } else if (base == "FLOAT") {
      option->transform(CLI::Validator(
          [](std::string& value) -> std::string {
            return IsDecimalNumber(value) ? "" : "'" + value + "' is not a number";
          },
          ""));
    }
  }
  for (CLI::App* command : app->get_subcommands([](CLI::App*) { return true; })) {
    FinishCommandLine(command);
  }
}

std::string OutputFileProblem(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::path p(path);
  if (fs::is_directory(p, error)) return "is a directory";
  // The file if it is there, else the directory it would be made in.
  const bool exists = fs::exists(p, error);
  const std::string target =
      exists ? path : (p.has_parent_path() ? p.parent_path().string() : std::string("."));
  if (!exists && fs::exists(target, error) && !fs::is_directory(target, error)) {
    return std::string("cannot write: ") + std::strerror(ENOTDIR);
  }
  if (::access(target.c_str(), exists ? W_OK : W_OK | X_OK) != 0) {
    return std::string("cannot write: ") + std::strerror(errno);
  }
  return "";
}

CLI::Validator OutputFile(bool dash_is_stdout) {
  return CLI::Validator(
      [dash_is_stdout](std::string& path) -> std::string {
        if (dash_is_stdout && path == "-") return "";
        const std::string problem = OutputFileProblem(path);
        return problem.empty() ? "" : path + ": " + problem;
      },
      "FILE");
}

CLI::Option* AddSetOption(CLI::App* command, std::vector<std::string>* overrides) {
  return command->add_option("--set", *overrides, "Override one config option, KEY=VALUE")
      ->type_name("KEY=VALUE");
}

CLI::Option* AddJsonOption(CLI::App* command, std::string* path, const std::string& what) {
  return command->add_option("--json", *path, "Write " + what + " as JSON to FILE")
      ->type_name("FILE")
      ->check(OutputFile());
}

}  // namespace tofguard::app
