// The command-line faces: each command parses its options, calls the library and prints.
#pragma once

#include <CLI/CLI.hpp>

namespace prehend::cli {

/// Adds `prehend info` to `app`; the callback prints the model's summary.
void add_info_command(CLI::App& app);

}  // namespace prehend::cli
