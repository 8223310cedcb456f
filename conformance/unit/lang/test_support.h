// Helpers shared by the front-end tests: run the front end on text, list diagnostics compactly.
#pragma once

#include <string>
#include <vector>

#include "core/lang/frontend.h"

namespace mpshade::lang::testing {

// Runs the whole front end on in-memory source (name decides the default dialect: *.islp is isl+).
FrontEndResult run(const std::string& text, const std::string& name = "test.isl", const FrontEndOptions& options = {});

// Every diagnostic and note as "file:line:col: severity: message" (file is the base name), or
// "severity: message" when it has no location.
std::vector<std::string> compact(const FrontEndResult& result);

// Only the messages (no location), for tests that care about the text.
std::vector<std::string> messages(const FrontEndResult& result);

std::string read_file(const std::string& path);

}  // namespace mpshade::lang::testing
