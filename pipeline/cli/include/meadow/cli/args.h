// Command lines of Meadow's programs, parsed by CLI11 (Debian's libcli11-dev) on Meadow's
// terms: each option is declared once with the message that says what it takes; --help and
// --version print the program's own text; a usage error is one sentence naming the option
// ("--jobs needs a number from 1 to 256", "unknown option '--bogus'"), the first on the line
// when there are several, which the program prints with its usage and exit code 2. An option
// given twice takes both values in turn (the last setting wins; a list, as --press, grows).
// A word with one dash is an option only as its whole name ("-out" is unknown, not -o "ut");
// a value follows its option or its long name and "=".
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace meadow::cli {

class Args {
 public:
  // `program`: the name CLI11 knows the command line by (it prints nothing itself).
  explicit Args(const std::string& program);
  ~Args();
  Args(const Args&) = delete;
  Args& operator=(const Args&) = delete;

  // An option with one value ("-o,--out" names its short and long forms; "--out=DIR" works
  // too). `missing`: the message when no value follows it (or what follows looks like a long
  // option); `take` turns the value into the setting and returns "" or the message for a
  // value it cannot use.
  void value(const std::string& names, const std::string& missing,
             std::function<std::string(const std::string&)> take);
  // An option without a value.
  void flag(const std::string& names, std::function<void()> set);
  // The arguments that are not options, each given to `take` in order (which returns "" or a
  // message: "more than one input").
  void positionals(std::function<std::string(const std::string&)> take);
  // A command (meadow-pack's info, validate, diff) with its own options and positionals,
  // declared on the Args returned; `chosen` is called when the command line names it.
  Args& command(const std::string& name, std::function<void()> chosen);

  // Parses argv (argv[0] is the program). Returns "" or the usage error's message. -h and
  // --help set help(), --version version(): the program then prints its text and exits 0,
  // whatever else the command line holds.
  std::string parse(int argc, const char* const* argv);
  bool help() const;
  bool version() const;

 private:
  struct State;
  Args(CLI::App* app, std::shared_ptr<State> state);
  void finish(std::vector<std::string> extras);  // positionals and unknown options, in order
  void scan();  // what CLI11 would read otherwise, before it reads the line
  std::unique_ptr<CLI::App> owned_;
  CLI::App* app_;
  std::shared_ptr<State> state_;  // shared by a program's Args and its commands'
  std::function<std::string(const std::string&)> positional_;
  std::vector<std::unique_ptr<Args>> commands_;
};

}  // namespace meadow::cli
