// meadow-view: maps arguments to settings and runs the viewer.
#include <cstdio>

#include "meadow/cli/heap.h"
#include "viewer.h"

int main(int argc, char** argv) {
  meadow::cli::tune_heap(meadow::cli::Arenas::PerThread);
  meadow::view::ViewerSettings settings;
  std::string message;
  bool exit_now = false;
  if (!meadow::view::parse_arguments(argc, argv, settings, message, exit_now)) {
    std::fprintf(stderr, "meadow-view: error: %s\nusage: meadow-view [SCENE_DIR|scene.mpk] [options]; see --help\n",
                 message.c_str());
    return 2;
  }
  if (exit_now) {
    std::fputs(message.c_str(), stdout);
    return 0;
  }
  return meadow::view::run_viewer(settings);
}
