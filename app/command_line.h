// What every subcommand's options share: the look of --help (metavariables FILE, DIR, N, X,
// KEY=VALUE, WxH, NAME; defaults in words, no CLI11 type names), one message for a number that
// is not one, and the check of an output file before any work starts.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace tofguard::app {

// An option's line in --help: `--cycles N   Number of cycles to run (default 300)`, a flag's
// `--no-matrix   Skip ...`. The metavariable is the option's type_name() when one was given
// (FILE, DIR, KEY=VALUE, WxH, NAME), else N for a whole number, X for a number, FILE / DIR for
// a path checked to exist, the choices for a fixed set (block|drop). Only the first long name
// is shown: the others are (deprecated) aliases. Descriptions wrap at 100 columns.
class HelpFormatter : public CLI::Formatter {
 public:
  HelpFormatter();
  // The name and metavariable in the first column, the description beside it, wrapped.
  std::string make_option(const CLI::Option* option, bool positional) const override;
  std::string make_option_name(const CLI::Option* option, bool positional) const override;
  std::string make_option_opts(const CLI::Option* option) const override;
  std::string make_option_desc(const CLI::Option* option) const override;
};

// The metavariable of `option` in --help (see HelpFormatter).
std::string Metavariable(const CLI::Option* option);

// For `app` and every subcommand below it: the HelpFormatter, and on each option of a
// numeric type (whole numbers, numbers) a first check that refuses a value that is none,
// "--cycles: 'abc' is not a whole number", before the option's range check. Call once every
// option exists.
void FinishCommandLine(CLI::App* app);

// Why `path` cannot be written ("is a directory", "cannot write: No such file or directory"),
// "" if it can: the file is writable, or does not exist in a directory that is.
std::string OutputFileProblem(const std::string& path);

// The check of an output file option (--json FILE): the path and OutputFileProblem at parse
// time, "--json: /tmp: is a directory". With dash_is_stdout, "-" (standard output) passes.
CLI::Validator OutputFile(bool dash_is_stdout = false);

// Options several commands share, spelled once: --set KEY=VALUE (repeatable) and --json FILE,
// checked up front with OutputFile. `what` ends "Write ... as JSON to FILE".
CLI::Option* AddSetOption(CLI::App* command, std::vector<std::string>* overrides);
CLI::Option* AddJsonOption(CLI::App* command, std::string* path, const std::string& what);

}  // namespace tofguard::app
