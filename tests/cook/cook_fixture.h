// Small source assets written by the tests themselves, and helpers to read packs back.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "meadow/cook/cook.h"
#include "meadow/pack/reader.h"

namespace meadow::test {

namespace fs = std::filesystem;

// A fresh folder named after the running test (ctest runs tests in parallel processes).
fs::path test_dir();

void write_text(const fs::path& p, const std::string& text);
// The bytes of a file; a file that cannot be read is a test failure naming it.
std::vector<uint8_t> read_bytes(const fs::path& p);
// An RGBA PNG, w x h, from a per-texel function.
void write_png(const fs::path& p, int w, int h, const std::function<uint32_t(int, int)>& rgba);

// OBJ text of a UV sphere (smooth, indexed), `name` object using `material`.
std::string sphere_obj(const std::string& name, const std::string& material, float radius, float cx, float cy,
                       float cz, int segments, int rings, int index_base);

// A small countryside: terrain (80 m square grid, two materials), a house box, two tree
// prototypes (trunk + leaf cards with an alpha texture), a balloon, lights and a tour. With
// `shelter`, also a roof on no walls (x -22..-18, z -20..-16, 3 m up) to stand under.
fs::path write_small_scene(const fs::path& dir, int tree_count = 12, bool shelter = false);

meadow::cook::CookResult cook_dir(const fs::path& input, const fs::path& out, unsigned jobs = 1, bool force = false);
std::string diags_text(const meadow::cook::CookResult& r);

pack::Pack open_pack(const fs::path& p);

// Positions of a Vertices chunk, dequantized with the batch's parameters.
std::vector<glm::vec3> batch_positions(const pack::Pack& p, const pack::Batch& b);

}  // namespace meadow::test
