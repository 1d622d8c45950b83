#include "meadow/cli/args.h"

#include <CLI/CLI.hpp>

#include <map>
#include <set>

namespace meadow::cli {

struct Args::State {
  std::vector<std::pair<size_t, std::string>> errors;  // (place on the line, message)
  bool help = false, version = false;
  std::vector<std::string> line;
  std::map<std::string, std::string> values;  // every spelling of an option with a value: its message when missing
  std::set<std::string> flags;                // every spelling of an option without one
  void error(size_t at, std::string message) {
    if (!message.empty()) errors.emplace_back(at, std::move(message));
  }
  // Where on the line the k-th value of the option spelt `names` stands.
  size_t place_of_value(const std::vector<std::string>& names, size_t k) const {
    size_t seen = 0;
    for (size_t i = 1; i < line.size(); ++i)
      for (const std::string& n : names) {
        const bool inline_value = line[i].rfind(n + "=", 0) == 0;
        if (line[i] != n && !inline_value) continue;
        if (seen++ == k) return inline_value ? i : i + 1;
      }
    return line.size();
  }
};

namespace {

// The terms every command line parser here is set up on: leftovers (arguments that are not a
// declared option) are kept for Args::finish, nothing is printed.
void configure(CLI::App& app) {
  app.allow_extras(true);
  app.set_help_flag();  // -h and --help are the program's own flags
}

std::vector<std::string> spellings(const std::string& names) {
  std::vector<std::string> out;
  size_t from = 0;
  while (from <= names.size()) {
    const size_t comma = std::min(names.find(',', from), names.size());
    if (comma > from) out.push_back(names.substr(from, comma - from));
    from = comma + 1;
  }
  return out;
}

}  // namespace

Args::Args(const std::string& program)
    : owned_(std::make_unique<CLI::App>("", program)), app_(owned_.get()), state_(std::make_shared<State>()) {
  configure(*app_);
}

Args::Args(CLI::App* app, std::shared_ptr<State> state) : app_(app), state_(std::move(state)) {
  configure(*app_);
}

Args::~Args() = default;

void Args::value(const std::string& names, const std::string& missing, std::function<std::string(const std::string&)> take) {
  const std::vector<std::string> spelt = spellings(names);
  for (const std::string& n : spelt) state_->values[n] = missing;
  // CLI11 gives an option the next argument whatever it is; one that looks like a long option
  // ("-o --force") means the value was left out. (One dash stays a value: "-3,2,1" is a
  // camera position.)
  CLI::Option* o = app_->add_option_function<std::vector<std::string>>(
      names, [s = state_.get(), take = std::move(take), missing, spelt](const std::vector<std::string>& values) {
        for (size_t k = 0; k < values.size(); ++k)
          s->error(s->place_of_value(spelt, k), values[k].rfind("--", 0) == 0 ? missing : take(values[k]));
      });
  o->expected(1)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)->allow_extra_args(false);
}

void Args::flag(const std::string& names, std::function<void()> set) {
  for (const std::string& n : spellings(names)) state_->flags.insert(n);
  app_->add_flag_callback(names, std::move(set))->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
}

void Args::positionals(std::function<std::string(const std::string&)> take) { positional_ = std::move(take); }

Args& Args::command(const std::string& name, std::function<void()> chosen) {
  app_->require_subcommand(0, 1);  // a later command's name is an argument of the first
  CLI::App* sub = app_->add_subcommand(name);
  sub->callback(std::move(chosen));
  commands_.push_back(std::unique_ptr<Args>(new Args(sub, state_)));
  return *commands_.back();
}

void Args::finish(std::vector<std::string> extras) {
  size_t at = 1;
  for (const std::string& a : extras) {
    // Its place: the next argument on the line that reads the same.
    size_t i = at;
    while (i < state_->line.size() && state_->line[i] != a) ++i;
    at = i < state_->line.size() ? i + 1 : at;
    if (!a.empty() && a[0] == '-') {
      state_->error(i, "unknown option '" + a + "'");
    } else if (positional_) {
      state_->error(i, positional_(a));
    } else {
      state_->error(i, "unexpected argument '" + a + "'");
    }
  }
}

// What CLI11 would read differently from Meadow's rule, found before it reads the line: a word
// with one dash that is not an option's whole name (CLI11 would split "-out" into -o and its
// value "ut", or read "-help" as -h), a value given to an option without one ("--force=no"),
// and "--" (CLI11's end of options). And --help, -h and --version, which win.
void Args::scan() {
  State& s = *state_;
  bool value_next = false;
  for (size_t i = 1; i < s.line.size(); ++i) {
    const std::string& a = s.line[i];
    if (value_next) {
      value_next = false;
      continue;
    }
    if (a == "-h" || a == "--help") s.help = true;
    if (a == "--version" && owned_) s.version = true;  // the program's own, not a command's
    if (a.size() < 2 || a[0] != '-') {
      if (a == "-") s.error(i, "unknown option '-'");
      continue;
    }
    const size_t eq = a.find('=');
    const std::string name = a[1] == '-' ? a.substr(0, eq) : a;
    if (a == "--") {
      s.error(i, "unknown option '--'");
    } else if (s.values.count(name)) {
      value_next = eq == std::string::npos || a[1] != '-';
    } else if (s.flags.count(name)) {
      if (name != a) s.error(i, "unknown option '" + a + "'");
    } else if (a[1] != '-' || a == "--help" || a == "--version") {
      if (a != "-h" && a != "--help" && a != "--version") s.error(i, "unknown option '" + a + "'");
    }
  }
}

std::string Args::parse(int argc, const char* const* argv) {
  State& s = *state_;
  s.line.assign(argv, argv + argc);
  scan();
  // Asked for help or the version, the program gives them, whatever else the line holds.
  if (s.help || s.version) return "";
  try {
    app_->parse(argc, argv);
    // Leftovers in order: the program's, then the chosen command's.
    finish(app_->remaining(false));
    for (const auto& c : commands_)
      if (c->app_->parsed()) c->finish(c->app_->remaining(false));
  } catch (const CLI::ArgumentMismatch& e) {
    // An option without its value: its own message, at the line's end (CLI11 names the option
    // first, by one of its spellings).
    const std::string what = e.what();
    const auto named = s.values.find(what.substr(0, what.find(':')));
    s.error(s.line.size(), named != s.values.end() ? named->second : what);
  } catch (const CLI::ParseError& e) {
    s.error(s.line.size(), e.what());
  }
  if (s.errors.empty()) return "";
  // The first on the line, as a reader of the line meets them.
  return std::min_element(s.errors.begin(), s.errors.end(),
                          [](const auto& x, const auto& y) { return x.first < y.first; })
      ->second;
}

bool Args::help() const { return state_->help; }
bool Args::version() const { return state_->version; }

}  // namespace meadow::cli
