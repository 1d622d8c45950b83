#include "meadow/cli/args.h"

#include <CLI/CLI.hpp>

namespace meadow::cli {

struct Args::State {
  std::string error;  // the first usage error found
  bool help = false, version = false;
  std::vector<Args*> all;  // the program's Args and its commands'
};

namespace {

// The terms every command line parser here is set up on: leftovers (arguments that are not a
// declared option) are kept for Args::finish, nothing is printed.
void configure(CLI::App& app) {
  app.allow_extras(true);
  app.set_help_flag();  // -h and --help are the program's own flags
}

}  // namespace

Args::Args(const std::string& program)
    : owned_(std::make_unique<CLI::App>("", program)), app_(owned_.get()), state_(std::make_shared<State>()) {
  configure(*app_);
  state_->all.push_back(this);
  flag("-h,--help", [s = state_.get()] { s->help = true; });
  flag("--version", [s = state_.get()] { s->version = true; });
}

Args::Args(CLI::App* app, std::shared_ptr<State> state) : app_(app), state_(std::move(state)) {
  configure(*app_);
  state_->all.push_back(this);
  flag("-h,--help", [s = state_.get()] { s->help = true; });
}

Args::~Args() = default;

void Args::value(const std::string& names, const std::string& missing, std::function<std::string(const std::string&)> take) {
  // CLI11 gives an option the next argument whatever it is; one that looks like a long option
  // ("-o --force") means the value was left out. (One dash stays a value: "-3,2,1" is a
  // camera position.)
  CLI::Option* o = app_->add_option_function<std::vector<std::string>>(
      names,
      [s = state_.get(), take = std::move(take), missing](const std::vector<std::string>& values) {
        for (const std::string& v : values) {
          if (!s->error.empty()) return;
          s->error = v.rfind("--", 0) == 0 ? missing : take(v);
        }
      });
  o->expected(1)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)->allow_extra_args(false);
  missing_.emplace_back(o->get_name(), missing);
}

void Args::flag(const std::string& names, std::function<void()> set) {
  app_->add_flag_callback(names, std::move(set))->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
}

void Args::positionals(std::function<std::string(const std::string&)> take) { positional_ = std::move(take); }

Args& Args::command(const std::string& name, std::function<void()> chosen) {
  CLI::App* sub = app_->add_subcommand(name);
  sub->callback(std::move(chosen));
  commands_.push_back(std::unique_ptr<Args>(new Args(sub, state_)));
  return *commands_.back();
}

void Args::finish(std::vector<std::string> extras) {
  for (const std::string& a : extras) {
    if (!state_->error.empty()) return;
    if (a.size() > 1 && a[0] == '-') {
      state_->error = "unknown option '" + a + "'";
    } else if (positional_) {
      state_->error = positional_(a);
    } else {
      state_->error = "unexpected argument '" + a + "'";
    }
  }
}

std::string Args::parse(int argc, const char* const* argv) {
  try {
    app_->parse(argc, argv);
  } catch (const CLI::ArgumentMismatch& e) {
    // An option without its value: its own message. CLI11's names the option first.
    const std::string what = e.what();
    if (state_->error.empty())
      for (const Args* a : state_->all)
        for (const auto& [name, message] : a->missing_)
          if (what.rfind(name + ":", 0) == 0) state_->error = message;
    if (state_->error.empty()) state_->error = what;
    return state_->error;
  } catch (const CLI::ParseError& e) {
    if (state_->error.empty()) state_->error = e.what();
    return state_->error;
  }
  // Asked for help or the version, the program gives them, whatever else the line holds.
  if (state_->help || state_->version) return "";
  if (!state_->error.empty()) return state_->error;
  // Leftovers in order: the program's, then the chosen command's.
  finish(app_->remaining(false));
  for (const auto& c : commands_)
    if (c->app_->parsed()) c->finish(c->app_->remaining(false));
  return state_->error;
}

bool Args::help() const { return state_->help; }
bool Args::version() const { return state_->version; }

}  // namespace meadow::cli
