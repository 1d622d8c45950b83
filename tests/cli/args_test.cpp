// The programs' command-line parser (pipeline/cli, over CLI11), and meadow-view's use of it.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "meadow/cli/args.h"
#include "viewer.h"

using meadow::cli::Args;

namespace {

// Parses `line` (words; the program's name first) with `args`.
std::string parse(Args& args, std::vector<std::string> line) {
  line.insert(line.begin(), "prog");
  std::vector<const char*> argv;
  for (const std::string& w : line) argv.push_back(w.c_str());
  return args.parse(int(argv.size()), argv.data());
}

struct Program {
  Args args{"prog"};
  std::string out;
  std::vector<std::string> inputs, keys;
  int jobs = 0;
  bool force = false;
  Program() {
    args.value("-o,--out", "-o needs a folder", [this](const std::string& v) {
      out = v;
      return std::string();
    });
    args.value("-j,--jobs", "--jobs needs a number", [this](const std::string& v) {
      if (v.empty() || v.find_first_not_of("0123456789") != std::string::npos) return std::string("--jobs needs a number");
      jobs = std::stoi(v);
      return std::string();
    });
    args.value("--press", "--press needs a value", [this](const std::string& v) {
      keys.push_back(v);
      return std::string();
    });
    args.flag("--force", [this] { force = true; });
    args.positionals([this](const std::string& v) {
      if (!inputs.empty()) return std::string("more than one input");
      inputs.push_back(v);
      return std::string();
    });
  }
};

}  // namespace

TEST(Args, TakesOptionsInEitherFormAndPositionalsAnywhere) {
  Program p;
  EXPECT_EQ(parse(p.args, {"in.obj", "-o", "out", "--jobs=3", "--force"}), "");
  EXPECT_EQ(p.out, "out");
  EXPECT_EQ(p.jobs, 3);
  EXPECT_TRUE(p.force);
  ASSERT_EQ(p.inputs.size(), 1u);
  EXPECT_EQ(p.inputs[0], "in.obj");
  Program q;
  EXPECT_EQ(parse(q.args, {"--out", "o2", "-j", "4", "x"}), "");
  EXPECT_EQ(q.out, "o2");
  EXPECT_EQ(q.jobs, 4);
}

TEST(Args, NamesTheOptionAndWhatItNeeds) {
  Program missing;
  EXPECT_EQ(parse(missing.args, {"in.obj", "-o"}), "-o needs a folder");
  Program followed;
  EXPECT_EQ(parse(followed.args, {"in.obj", "-o", "--force"}), "-o needs a folder") << "an option is not a value";
  Program bad;
  EXPECT_EQ(parse(bad.args, {"--jobs", "many"}), "--jobs needs a number");
  Program unknown;
  EXPECT_EQ(parse(unknown.args, {"in.obj", "--bogus", "5"}), "unknown option '--bogus'");
  Program two;
  EXPECT_EQ(parse(two.args, {"a.obj", "b.obj"}), "more than one input");
}

TEST(Args, AWordWithOneDashIsAnOptionOnlyAsItsWholeName) {
  for (const char* word : {"-out", "-help", "-fj", "-j4", "-o=x"}) {
    Program p;
    EXPECT_EQ(parse(p.args, {"in.obj", word}), std::string("unknown option '") + word + "'");
    EXPECT_FALSE(p.args.help()) << word;
  }
  Program flag_value;
  EXPECT_EQ(parse(flag_value.args, {"in.obj", "--force=no"}), "unknown option '--force=no'");
  Program dashes;
  EXPECT_EQ(parse(dashes.args, {"in.obj", "--", "x"}), "unknown option '--'");
  Program dash;
  EXPECT_EQ(parse(dash.args, {"-"}), "unknown option '-'");
}

TEST(Args, TheFirstErrorOnTheLineIsTheOneTold) {
  Program p;
  EXPECT_EQ(parse(p.args, {"a.obj", "b.obj", "-j", "x"}), "more than one input");
  Program q;
  EXPECT_EQ(parse(q.args, {"--press", "N", "--jobs", "x", "--bogus"}), "--jobs needs a number");
  Program r;
  EXPECT_EQ(parse(r.args, {"--bogus", "--jobs", "x"}), "unknown option '--bogus'");
  Program t;
  EXPECT_EQ(parse(t.args, {"--help", "-o"}), "") << "help wins, even over a missing value";
  EXPECT_TRUE(t.args.help());
}

TEST(Args, AnOptionGivenTwiceTakesBothValuesInTurn) {
  Program p;
  EXPECT_EQ(parse(p.args, {"--press", "N", "-j", "1", "--press", "F", "--jobs", "2"}), "");
  EXPECT_EQ(p.keys, (std::vector<std::string>{"N", "F"}));
  EXPECT_EQ(p.jobs, 2) << "the last setting wins";
}

TEST(Args, ANegativeNumberIsAValue) {
  Program p;
  EXPECT_EQ(parse(p.args, {"-o", "-3,2,1", "in"}), "");
  EXPECT_EQ(p.out, "-3,2,1");
}

TEST(Args, HelpAndVersionWinOverEverythingElse) {
  Program p;
  EXPECT_EQ(parse(p.args, {"--bogus", "--help"}), "");
  EXPECT_TRUE(p.args.help());
  Program q;
  EXPECT_EQ(parse(q.args, {"-h"}), "");
  EXPECT_TRUE(q.args.help());
  Program r;
  EXPECT_EQ(parse(r.args, {"--version", "-j", "x"}), "");
  EXPECT_TRUE(r.args.version());
  EXPECT_FALSE(r.args.help());
}

TEST(Args, CommandsHaveTheirOwnOptionsAndPositionals) {
  Args args("prog");
  std::string chosen;
  std::vector<std::string> paths;
  bool json = false;
  args.positionals([](const std::string& v) { return "unknown command '" + v + "'"; });
  Args& info = args.command("info", [&] { chosen = "info"; });
  info.flag("--json", [&] { json = true; });
  info.positionals([&](const std::string& v) {
    paths.push_back(v);
    return std::string();
  });
  args.command("diff", [&] { chosen = "diff"; });
  EXPECT_EQ(parse(args, {"info", "a.mpk", "--json"}), "");
  EXPECT_EQ(chosen, "info");
  EXPECT_TRUE(json);
  EXPECT_EQ(paths, std::vector<std::string>{"a.mpk"});

  // One command a line: a later command's name is an argument of the first.
  Args one("prog");
  std::string which;
  std::vector<std::string> args_of_one;
  one.command("validate", [&] { which = "validate"; }).positionals([&](const std::string& v) {
    args_of_one.push_back(v);
    return std::string();
  });
  one.command("diff", [&] { which = "diff"; });
  EXPECT_EQ(parse(one, {"validate", "a.mpk", "diff", "b.mpk"}), "");
  EXPECT_EQ(which, "validate");
  EXPECT_EQ(args_of_one, (std::vector<std::string>{"a.mpk", "diff", "b.mpk"}));

  Args other("prog");
  other.positionals([](const std::string& v) { return "unknown command '" + v + "'"; });
  other.command("info", [] {}).flag("--json", [] {});
  EXPECT_EQ(parse(other, {"frobnicate", "x"}), "unknown command 'frobnicate'");
  Args third("prog");
  third.command("info", [] {}).positionals([](const std::string&) { return std::string(); });
  EXPECT_EQ(parse(third, {"info", "--bogus", "a"}), "unknown option '--bogus'");
  Args fourth("prog");
  fourth.command("info", [] {});
  EXPECT_EQ(parse(fourth, {"info", "--help"}), "");
  EXPECT_TRUE(fourth.help());
}

namespace {

struct Viewer {
  meadow::view::ViewerSettings s;
  std::string message;
  bool exit_now = false;
  bool ok = false;
  explicit Viewer(std::vector<std::string> line) {
    line.insert(line.begin(), "meadow-view");
    std::vector<char*> argv;
    for (std::string& w : line) argv.push_back(w.data());
    ok = meadow::view::parse_arguments(int(argv.size()), argv.data(), s, message, exit_now);
  }
};

}  // namespace

TEST(ViewerArguments, EveryOptionReachesItsSetting) {
  Viewer v({"scene_dir", "--headless", "--size", "320x180", "--frames", "7", "--screenshot", "s.png", "--capture", "cap",
            "--stats", "st.json", "--camera", "-1,2,-3.5:4,5,6", "--time", "12.5", "--fixed-dt", "0.25", "--seed", "9",
            "--press", "N F", "--press", "7", "--hold", "W", "--vsync", "off", "--msaa", "4", "--shadow-size", "0", "--reflections", "off",
            "--smoke", "off", "--wind", "0.5"});
  ASSERT_TRUE(v.ok) << v.message;
  EXPECT_FALSE(v.exit_now);
  EXPECT_EQ(v.s.scene, "scene_dir");
  EXPECT_TRUE(v.s.headless);
  EXPECT_EQ(v.s.width, 320);
  EXPECT_EQ(v.s.height, 180);
  EXPECT_EQ(v.s.frames, 7);
  EXPECT_EQ(v.s.screenshot, "s.png");
  EXPECT_EQ(v.s.capture_dir, "cap");
  EXPECT_EQ(v.s.stats, "st.json");
  ASSERT_TRUE(v.s.camera);
  EXPECT_EQ(v.s.camera->first, glm::vec3(-1, 2, -3.5f));
  EXPECT_EQ(v.s.camera->second, glm::vec3(4, 5, 6));
  EXPECT_EQ(v.s.start_time, 12.5f);
  ASSERT_TRUE(v.s.fixed_dt);
  EXPECT_EQ(*v.s.fixed_dt, 0.25f);
  EXPECT_EQ(v.s.seed, 9u);
  EXPECT_EQ(v.s.presses.size(), 3u);
  EXPECT_EQ(v.s.held.size(), 1u);
  EXPECT_FALSE(v.s.vsync);
  EXPECT_EQ(v.s.msaa, 4);
  EXPECT_EQ(v.s.shadow_size, 0);
  EXPECT_FALSE(v.s.reflections);
  EXPECT_FALSE(v.s.smoke);
  EXPECT_EQ(v.s.wind, 0.5f);
}

TEST(ViewerArguments, AUsageErrorSaysWhatTheOptionNeeds) {
  const std::pair<std::vector<std::string>, std::string> cases[] = {
      {{"--size", "10"}, "--size needs WxH between 16 and 8192"},
      {{"--size"}, "--size needs a value"},
      {{"--frames", "0"}, "--frames needs a positive number"},
      {{"--press", "Q"}, "--press: unknown key 'Q'"},
      {{"--hold", "W Q"}, "--hold: unknown key 'Q'"},
      {{"--msaa", "3"}, "--msaa needs 1, 2, 4, 8 or auto"},
      {{"--vsync", "maybe"}, "--vsync needs on or off"},
      {{"--reflections", "no"}, "--reflections needs on or off"},
      {{"--smoke", "thick"}, "--smoke needs on or off"},
      {{"--wind", "2.5"}, "--wind needs a number from 0 (calm) to 2"},
      {{"--wind", "-0.5"}, "--wind needs a number from 0 (calm) to 2"},
      {{"--wind", "calm"}, "--wind needs a number from 0 (calm) to 2"},
      {{"--shadow-size", "10"}, "--shadow-size needs 0 (no shadows), auto, or a size from 64 to 8192"},
      {{"--time", "-1"}, "--time needs a number of seconds"},
      {{"--fixed-dt", "20"}, "--fixed-dt needs a number of seconds"},
      {{"--camera", "1,2"}, "--camera needs X,Y,Z:TX,TY,TZ"},
      {{"--bogus"}, "unknown option '--bogus'"},
      {{"a", "b"}, "more than one scene"},
  };
  for (const auto& [line, message] : cases) {
    Viewer v(line);
    EXPECT_FALSE(v.ok) << line[0];
    EXPECT_EQ(v.message, message);
  }
}

TEST(ViewerArguments, HelpListsEveryKey) {
  Viewer v({"--help"});
  EXPECT_TRUE(v.ok);
  EXPECT_TRUE(v.exit_now);
  for (const char* key : {"W/A/S/D", "TAB", " C ", "1 wireframe", "2 points", "3 solid", "N day/night", "F fog", "7/8",
                          "L point lights", "5/6", "P rain", "T storm", "K snow", "M the shadow", "0 tour", "H overlay", "Esc"})
    EXPECT_NE(v.message.find(key), std::string::npos) << key;
  Viewer version({"--version"});
  EXPECT_TRUE(version.exit_now);
  EXPECT_EQ(version.message.rfind("meadow-view ", 0), 0u);
}
