#pragma once
// Command lines of every binary: a thin front of CLI11, compiled once in src/cli.cpp.
//
// Why not CLI11 in each main: its header defines its validators as objects in every file that
// includes it, and compiling them cost about 9 s per binary (27 binaries, about 2 minutes of
// the 2-core CI build). The names follow CLI11's, so a main reads as CLI11 code:
//
//   agdds::cli::App app{"what the program does"};
//   app.add_option("--threads", threads, "worker threads")->check(agdds::cli::Range(1, 64));
//   AGDDS_CLI_PARSE(app, argc, argv);   // --help, or a usage error: prints and returns its code

#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace agdds::cli {

/// A check on an option's value(s), for Option::check.
struct Check {
  enum class Kind { kRange, kPositive, kNonNegative, kOneOf, kExistingFile, kExistingDirectory, kExistingPath };
  Kind kind;
  double lo = 0, hi = 0;
  bool integer = false;  // a range of integers (its help says INT, not FLOAT)
  std::vector<std::string> values;
};

/// Value within [lo, hi] (each value, for a repeated or list option).
template <typename A, typename B>
Check Range(A lo, B hi) {
  return {Check::Kind::kRange, static_cast<double>(lo), static_cast<double>(hi),
          std::is_integral_v<A> && std::is_integral_v<B>, {}};
}
/// One of `values`.
inline Check IsMember(std::vector<std::string> values) { return {Check::Kind::kOneOf, 0, 0, false, std::move(values)}; }
inline const Check PositiveNumber{Check::Kind::kPositive, 0, 0, false, {}};
inline const Check NonNegativeNumber{Check::Kind::kNonNegative, 0, 0, false, {}};
inline const Check ExistingFile{Check::Kind::kExistingFile, 0, 0, false, {}};
inline const Check ExistingDirectory{Check::Kind::kExistingDirectory, 0, 0, false, {}};
inline const Check ExistingPath{Check::Kind::kExistingPath, 0, 0, false, {}};

/// One option or flag of an App; the App owns it (pointers stay valid while the App lives).
class Option {
 public:
  explicit Option(CLI::Option* o) : o_(o) {}
  Option* check(const Check& c);
  Option* required(bool value = true);
  /// Shows the variable's value at definition as the default in --help.
  Option* capture_default_str();
  /// Splits each value at `c` ("1,2,3").
  Option* delimiter(char c);
  /// Exactly n values.
  Option* expected(int n);
  /// Only allowed together with `other`.
  Option* needs(Option* other);
  /// Called with each value as it is parsed.
  Option* each(std::function<void(const std::string&)> f);
  /// false: `--opt a b` takes only `a` (positional arguments may follow).
  Option* allow_extra_args(bool value);
  /// How often it was given.
  std::size_t count() const;

 private:
  CLI::Option* o_;
};

class App {
 public:
  explicit App(const std::string& description);
  ~App();
  App(const App&) = delete;
  App& operator=(const App&) = delete;

  /// `names`: "--long", "-s,--long", or a positional name. Defined for the integer, floating-point,
  /// string, bool and std::vector of those types (src/cli.cpp; another type is a link error there).
  template <typename T>
  Option* add_option(const std::string& names, T& value, const std::string& description = "");
  /// An option whose value goes to `f` (int only).
  template <typename T>
  Option* add_option_function(const std::string& names, std::function<void(const T&)> f, const std::string& description = "");
  /// A flag: bool (set; "!--name" clears it) or an integer (how often it was given).
  template <typename T>
  Option* add_flag(const std::string& names, T& value, const std::string& description = "");
  App* add_subcommand(const std::string& name, const std::string& description);
  /// At least and at most `n` subcommands.
  App* require_subcommand(int n);
  /// A subcommand accepts its parent's options too.
  App* fallthrough();
  /// Options given more than once keep their last value (the default is an error).
  App* last_value_wins();
  /// Whether this (sub)command was given.
  bool parsed() const;
  /// How often option `name` was given.
  std::size_t count(const std::string& name) const;
  /// Parses the command line. std::nullopt: go on; otherwise the exit code, after printing the help
  /// (0) or the usage error with a hint to --help (CLI11's code, non-zero).
  std::optional<int> parse(int argc, char** argv);

 private:
  explicit App(CLI::App* borrowed);
  Option* keep(CLI::Option* o);

  std::unique_ptr<CLI::App> owned_;
  CLI::App* app_;
  std::deque<Option> options_;
  std::deque<std::unique_ptr<App>> subcommands_;
};

}  // namespace agdds::cli

/// Parses argv with `app`; returns from the enclosing function (main) on --help or a usage error.
#define AGDDS_CLI_PARSE(app, argc, argv)                          \
  do {                                                            \
    if (const auto agdds_cli_exit = (app).parse((argc), (argv))) \
      return *agdds_cli_exit;                                     \
  } while (false)
