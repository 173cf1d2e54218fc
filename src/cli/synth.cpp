// prehend synth objects --out DIR [--count N] [--seed S]: the synthetic object catalogue
// (docs/synth.md). Every object it writes is synthetic.
#include "prehend/cli/commands.h"
#include "prehend/error.h"
#include "prehend/synth/catalogue.h"

#include <iostream>
#include <memory>

namespace prehend::cli {

void add_synth_command(CLI::App& app) {
  CLI::App* synth_cmd = app.add_subcommand("synth", "synthetic data: objects (docs/synth.md)");
  synth_cmd->require_subcommand(1);

  struct ObjectsArgs {
    std::string out;
    std::size_t count = synth::families().size();
    std::uint64_t seed = 1;
  };
  auto args = std::make_shared<ObjectsArgs>();
  CLI::App* objects = synth_cmd->add_subcommand(
      "objects", "write synthetic objects (STEP, STL, per-triangle labels, manifest.json)");
  objects->add_option("--out", args->out, "output directory (created)")->required();
  objects->add_option("--count", args->count, "number of objects; families are taken in turn")
      ->check(CLI::Range(std::size_t{1}, std::size_t{100000}));
  objects->add_option("--seed", args->seed, "random seed of the catalogue");
  objects->callback([args] {
    synth::CatalogueOptions options;
    options.count = args->count;
    options.seed = args->seed;
    const auto written = synth::write_catalogue(args->out, options);
    for (const auto& w : written)
      std::cout << w.spec.name << "  " << w.spec.family << "  " << w.triangles << " triangles ("
                << w.handle_triangles << " handle)\n";
    std::cout << written.size() << " synthetic objects and manifest.json written to " << args->out
              << "\n";
  });
}

}  // namespace prehend::cli
