// The command-line faces: each command parses its options, calls the library and prints.
#pragma once

#include <CLI/CLI.hpp>

namespace prehend::cli {

/// Adds `prehend info` to `app`; the callback prints the model's summary.
void add_info_command(CLI::App& app);

/// Adds `prehend db {init|add-model|stats|export|filter|import}` (src/cli/db.cpp).
void add_db_command(CLI::App& app);

/// Adds `prehend serve` (src/cli/serve.cpp): the crowdsourcing server.
void add_serve_command(CLI::App& app);

/// Adds `prehend synth objects` (src/cli/synth.cpp): the synthetic object catalogue.
void add_synth_command(CLI::App& app);

}  // namespace prehend::cli
