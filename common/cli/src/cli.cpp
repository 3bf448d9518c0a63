// The one file that compiles CLI11 (see the header for why).
#include "agdds/cli/cli.hpp"

#include <CLI/CLI.hpp>

namespace agdds::cli {

Option* Option::check(const Check& c) {
  switch (c.kind) {
    case Check::Kind::kRange:
      if (c.integer)
        o_->check(CLI::Range(static_cast<long long>(c.lo), static_cast<long long>(c.hi)));
      else
        o_->check(CLI::Range(c.lo, c.hi));
      break;
    case Check::Kind::kPositive:
      o_->check(CLI::PositiveNumber);
      break;
    case Check::Kind::kNonNegative:
      o_->check(CLI::NonNegativeNumber);
      break;
    case Check::Kind::kOneOf:
      o_->check(CLI::IsMember(c.values));
      break;
    case Check::Kind::kExistingFile:
      o_->check(CLI::ExistingFile);
      break;
    case Check::Kind::kExistingDirectory:
      o_->check(CLI::ExistingDirectory);
      break;
    case Check::Kind::kExistingPath:
      o_->check(CLI::ExistingPath);
      break;
  }
  return this;
}

Option* Option::required(bool value) {
  o_->required(value);
  return this;
}

Option* Option::capture_default_str() {
  o_->capture_default_str();
  return this;
}

Option* Option::delimiter(char c) {
  o_->delimiter(c);
  return this;
}

Option* Option::expected(int n) {
  o_->expected(n);
  return this;
}

Option* Option::needs(Option* other) {
  o_->needs(other->o_);
  return this;
}

Option* Option::each(std::function<void(const std::string&)> f) {
  o_->each(std::move(f));
  return this;
}

Option* Option::allow_extra_args(bool value) {
  o_->allow_extra_args(value);
  return this;
}

std::size_t Option::count() const { return o_->count(); }

App::App(const std::string& description) : owned_(std::make_unique<CLI::App>(description)), app_(owned_.get()) {}
App::App(CLI::App* borrowed) : app_(borrowed) {}
App::~App() = default;

Option* App::keep(CLI::Option* o) {
  options_.emplace_back(o);
  return &options_.back();
}

template <typename T>
Option* App::add_option(const std::string& names, T& value, const std::string& description) {
  return keep(app_->add_option(names, value, description));
}

template <typename T>
Option* App::add_option_function(const std::string& names, std::function<void(const T&)> f, const std::string& description) {
  return keep(app_->add_option_function<T>(names, std::move(f), description));
}

template <typename T>
Option* App::add_flag(const std::string& names, T& value, const std::string& description) {
  return keep(app_->add_flag(names, value, description));
}

App* App::add_subcommand(const std::string& name, const std::string& description) {
  subcommands_.push_back(std::unique_ptr<App>(new App(app_->add_subcommand(name, description))));
  return subcommands_.back().get();
}

App* App::require_subcommand(int n) {
  app_->require_subcommand(n);
  return this;
}

App* App::fallthrough() {
  app_->fallthrough();
  return this;
}

App* App::last_value_wins() {
  app_->option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  return this;
}

bool App::parsed() const { return app_->parsed(); }

std::size_t App::count(const std::string& name) const { return app_->count(name); }

std::optional<int> App::parse(int argc, char** argv) {
  try {
    app_->parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app_->exit(e);
  }
  return std::nullopt;
}

// The value types the binaries bind (add one here when a main needs another).
#define AGDDS_CLI_OPTION_TYPE(T)                                                          \
  template Option* App::add_option<T>(const std::string&, T&, const std::string&);        \
  template Option* App::add_option<std::vector<T>>(const std::string&, std::vector<T>&,   \
                                                   const std::string&);
AGDDS_CLI_OPTION_TYPE(int)
AGDDS_CLI_OPTION_TYPE(unsigned)
AGDDS_CLI_OPTION_TYPE(long)
AGDDS_CLI_OPTION_TYPE(unsigned long)
AGDDS_CLI_OPTION_TYPE(long long)
AGDDS_CLI_OPTION_TYPE(unsigned long long)
AGDDS_CLI_OPTION_TYPE(float)
AGDDS_CLI_OPTION_TYPE(double)
AGDDS_CLI_OPTION_TYPE(std::string)
template Option* App::add_option<bool>(const std::string&, bool&, const std::string&);
#undef AGDDS_CLI_OPTION_TYPE
template Option* App::add_option_function<int>(const std::string&, std::function<void(const int&)>, const std::string&);
template Option* App::add_flag<bool>(const std::string&, bool&, const std::string&);
template Option* App::add_flag<int>(const std::string&, int&, const std::string&);

}  // namespace agdds::cli
