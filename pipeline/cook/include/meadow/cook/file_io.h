// Reading a whole file in one go: sized by fstat, read with read(2). The streams' byte-wise
// iterators cost milliseconds per megabyte, which a cook of a few inputs notices.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace meadow::cook {

// False when the file cannot be opened or read; `error` then says why (strerror).
bool read_file(const std::filesystem::path& path, std::vector<uint8_t>& out, std::string& error);
bool read_file(const std::filesystem::path& path, std::string& out, std::string& error);

// A path's extension in lower case (".OBJ" -> ".obj"): how the cooker tells formats apart.
std::string lower_extension(const std::filesystem::path& path);

}  // namespace meadow::cook
