// A whole file read into a string: the one reader of the files the CLI and api/ take from disk
// (case, route and profile files, tokens).
#pragma once

#include <string>

namespace wheelwear::base {

// False if the file cannot be opened.
bool ReadFile(const std::string& path, std::string* text);

}  // namespace wheelwear::base
