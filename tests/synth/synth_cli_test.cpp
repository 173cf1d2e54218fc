// `prehend synth objects` end to end: the executable writes the files the manifest names.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace {

namespace fs = std::filesystem;

int run(const std::string& args) {
  const int status =
      std::system((std::string(PREHEND_BIN) + " " + args + " >/dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(SynthCli, ObjectsWritesManifestAndFiles) {
  const fs::path dir =
      fs::temp_directory_path() / ("prehend_synth_cli_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  ASSERT_EQ(run("synth objects --out " + dir.string() + " --count 3 --seed 4"), 0);
  std::ifstream in(dir / "manifest.json");
  const nlohmann::json manifest = nlohmann::json::parse(in);
  EXPECT_TRUE(manifest["synthetic"].get<bool>());
  EXPECT_EQ(manifest["seed"].get<int>(), 4);
  ASSERT_EQ(manifest["objects"].size(), 3u);
  for (const auto& o : manifest["objects"])
    for (const char* key : {"step", "stl", "labels"})
      EXPECT_TRUE(fs::is_regular_file(dir / o[key].get<std::string>())) << o[key];
  EXPECT_EQ(run("synth objects --out " + dir.string() + " --count 0"), 2);
  EXPECT_EQ(run("synth objects --count 2"), 2);  // --out is required
  fs::remove_all(dir);
}

}  // namespace
