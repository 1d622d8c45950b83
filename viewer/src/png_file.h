// The viewer's files on disk: PNG frames (screenshots, captured frames) and whole-file writes
// (the --stats JSON), none of them touching GL.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

namespace meadow::view {

// Written whole or not at all (pack::write_file_atomic: a temporary file beside it, renamed
// over it), so a viewer ended in the middle (stop.h's watchdog, a kill) leaves the old file or
// none; the watchdog removes the temporary one.
bool write_whole(const std::filesystem::path& path, std::span<const uint8_t> bytes);

// `rgba` (w x h RGBA8, top row first) as a PNG in `encoded` (appended to). False when libpng
// failed.
bool png_encode(int w, int h, const std::vector<uint8_t>& rgba, std::vector<uint8_t>& encoded);

// Encoded in memory, then written whole.
bool write_png(const std::filesystem::path& path, int w, int h, const std::vector<uint8_t>& rgba);

}  // namespace meadow::view
