// `prehend comfort` end to end (the built binary): one pair on the command line, a predict JSON,
// units and z-up frames read back consistently, the HTML view, and malformed input (exit 2).
#include "support/test_support.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

namespace prehend {
namespace {

using nlohmann::json;
using test::run_command;
using test::slurp;

// A closed 300 x 200 x 250 mm box (x, y, z) centred on the origin, as OFF; `zup` turns it so the
// model's up is +z and its front -y (input = (x, -z_c, y_c) of the canonical point).
std::string write_box(const test::TempDir& dir, const std::string& name, bool zup) {
  std::ofstream f(dir.path(name));
  f << "OFF\n8 12 0\n";
  for (int i = 0; i < 8; ++i) {
    const double x = (i & 1) ? 150 : -150, y = (i & 2) ? 100 : -100, z = (i & 4) ? 125 : -125;
    if (zup)
      f << x << " " << -z << " " << y << "\n";
    else
      f << x << " " << y << " " << z << "\n";
  }
  f << "3 0 2 3\n3 0 3 1\n3 4 5 7\n3 4 7 6\n3 0 1 5\n3 0 5 4\n"
       "3 2 6 7\n3 2 7 3\n3 0 4 6\n3 0 6 2\n3 1 3 7\n3 1 7 5\n";
  return dir.path(name);
}

std::string write_text(const test::TempDir& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir.path(name)) << text;
  return dir.path(name);
}

json predict_json(const std::string& unit, const json& up, const json& front, const json& grasps) {
  return {{"model", "box.off"}, {"unit", unit}, {"frame", {{"up", up}, {"front", front}}}, {"grasps", grasps}};
}

json grasp(int rank, double p, json rp, json rn, json lp, json ln) {
  return {{"rank", rank}, {"probability", p}, {"right", {{"position", rp}, {"normal", rn}}},
          {"left", {{"position", lp}, {"normal", ln}}}};
}

class ComfortCli : public ::testing::Test {
 protected:
  test::TempDir dir_{"prehend_comfort_cli_"};
  test::CommandResult comfort(std::vector<std::string> args) {
    args.insert(args.begin(), {PREHEND_BIN, "comfort"});
    return run_command(args, dir_.dir());
  }
};

TEST_F(ComfortCli, OnePairOnTheCommandLine) {
  const std::string box = write_box(dir_, "box.off", false), out = dir_.path("c.json");
  const auto r = comfort({box, "--unit", "mm", "--right", "150,0,0", "--right-normal", "1,0,0", "--left",
                          "-150,0,0", "--left-normal", "-1,0,0", "--json", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(slurp(out));
  EXPECT_NEAR(j["mass_kg"].get<double>(), 1000 * 0.3 * 0.2 * 0.25, 1e-6);  // 15 kg at 1000 kg/m^3
  ASSERT_EQ(j["grasps"].size(), 1u);
  const json& c = j["grasps"][0]["comfort"];
  EXPECT_TRUE(c["reachable"].get<bool>()) << c["problem"];
  EXPECT_NEAR(c["niosh"]["h_cm"].get<double>(), 32.5, 1e-6);  // 0.20 m gap + half the 0.25 m depth
  EXPECT_EQ(c["rula"]["right"]["force"], 2);                   // 15 kg > 10 kg, intermittent
  EXPECT_NE(r.out.find("RULA"), std::string::npos);
}

TEST_F(ComfortCli, PredictJsonInMillimetresAndAZUpFrameReadsBackTheSame) {
  const std::string box = write_box(dir_, "box.off", false), zbox = write_box(dir_, "zbox.off", true);
  // Canonical grasps: a side squeeze, and both palms on top.
  const json grasps_y = json::array({grasp(1, 0.97, {150, 0, 0}, {1, 0, 0}, {-150, 0, 0}, {-1, 0, 0}),
                                     grasp(2, 0.02, {100, 100, 0}, {0, 1, 0}, {-100, 100, 0}, {0, 1, 0})});
  // The same in the z-up model's coordinates: input = (x, -z, y).
  const json grasps_z = json::array({grasp(1, 0.97, {150, 0, 0}, {1, 0, 0}, {-150, 0, 0}, {-1, 0, 0}),
                                     grasp(2, 0.02, {100, 0, 100}, {0, 0, 1}, {-100, 0, 100}, {0, 0, 1})});
  const std::string py = write_text(dir_, "py.json", predict_json("mm", {0, 1, 0}, {0, 0, 1}, grasps_y).dump());
  const std::string pz = write_text(dir_, "pz.json", predict_json("mm", {0, 0, 1}, {0, -1, 0}, grasps_z).dump());
  const std::string oy = dir_.path("oy.json"), oz = dir_.path("oz.json");
  auto a = comfort({box, "--unit", "mm", "--grasps", py, "--json", oy});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  auto b = comfort({zbox, "--unit", "mm", "--up", "z", "--front", "-y", "--grasps", pz, "--json", oz});
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const json jy = json::parse(slurp(oy)), jz = json::parse(slurp(oz));
  ASSERT_EQ(jy["grasps"].size(), 2u);
  ASSERT_EQ(jz["grasps"].size(), 2u);
  for (int k = 0; k < 2; ++k) {
    const json& cy = jy["grasps"][k]["comfort"];
    const json& cz = jz["grasps"][k]["comfort"];
    EXPECT_EQ(jy["grasps"][k]["probability"], jz["grasps"][k]["probability"]);
    EXPECT_EQ(cy["rula"], cz["rula"]) << k;
    EXPECT_NEAR(cy["niosh"]["h_cm"].get<double>(), cz["niosh"]["h_cm"].get<double>(), 1e-6);
    EXPECT_NEAR(cy["niosh"]["v_cm"].get<double>(), cz["niosh"]["v_cm"].get<double>(), 1e-6);
    EXPECT_NEAR(cy["right_arm"]["angles_deg"]["elbow_flexion"].get<double>(),
                cz["right_arm"]["angles_deg"]["elbow_flexion"].get<double>(), 1e-4);
  }
  // The predict file's unit wins over a model read in another unit: positions in metres.
  const json grasps_m = json::array({grasp(1, 0.97, {0.15, 0, 0}, {1, 0, 0}, {-0.15, 0, 0}, {-1, 0, 0})});
  const std::string pm = write_text(dir_, "pm.json", predict_json("m", {0, 1, 0}, {0, 0, 1}, grasps_m).dump());
  const std::string om = dir_.path("om.json");
  ASSERT_EQ(comfort({box, "--unit", "mm", "--grasps", pm, "--json", om}).exit_code, 0);
  EXPECT_EQ(json::parse(slurp(om))["grasps"][0]["comfort"]["rula"], jy["grasps"][0]["comfort"]["rula"]);
}

TEST_F(ComfortCli, HtmlViewHoldsThePosture) {
  const std::string box = write_box(dir_, "box.off", false), html = dir_.path("c.html");
  const auto r = comfort({box, "--unit", "mm", "--right", "150,0,0", "--right-normal", "1,0,0", "--left",
                          "-150,0,0", "--left-normal", "-1,0,0", "--html", html});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string page = slurp(html);
  EXPECT_NE(page.find("prehend-data"), std::string::npos);
  EXPECT_NE(page.find("joints_m"), std::string::npos);
  EXPECT_NE(page.find("body_from_canonical_m"), std::string::npos);
}

TEST_F(ComfortCli, MalformedInputIsOneLineAndExitTwo) {
  const std::string box = write_box(dir_, "box.off", false);
  const json good = grasp(1, 0.5, {150, 0, 0}, {1, 0, 0}, {-150, 0, 0}, {-1, 0, 0});
  json two_numbers = good;
  two_numbers["left"]["position"] = {1, 2};
  json no_normal = good;
  no_normal["right"].erase("normal");
  json text_pos = good;
  text_pos["right"]["position"] = {"a", 0, 0};
  const std::vector<std::pair<std::string, std::string>> files = {
      {"not json {", "not JSON"},
      {"[1, 2]", "expected a JSON object"},
      {json{{"unit", "mm"}}.dump(), "grasps: missing"},
      {json{{"grasps", json::array({good})}}.dump(), "unit: missing"},
      {predict_json("furlong", {0, 1, 0}, {0, 0, 1}, json::array({good})).dump(), "furlong"},
      {predict_json("mm", {0, 0, 1}, {0, -1, 0}, json::array({good})).dump(), "frame"},
      {predict_json("mm", {0, 1, 0}, {0, 0, 1}, json::array()).dump(), "empty"},
      {predict_json("mm", {0, 1, 0}, {0, 0, 1}, json::array({two_numbers})).dump(), "grasps[0].left.position"},
      {predict_json("mm", {0, 1, 0}, {0, 0, 1}, json::array({no_normal})).dump(), "grasps[0].right.normal: missing"},
      {predict_json("mm", {0, 1, 0}, {0, 0, 1}, json::array({text_pos})).dump(), "grasps[0].right.position"},
      {predict_json("mm", {0, 1, 0}, {0, 0, 1}, json::array({1})).dump(), "grasps[0]: expected an object"},
  };
  int i = 0;
  for (const auto& [text, says] : files) {
    const std::string path = write_text(dir_, "bad" + std::to_string(i++) + ".json", text);
    const auto r = comfort({box, "--unit", "mm", "--grasps", path});
    EXPECT_EQ(r.exit_code, 2) << text;
    EXPECT_NE(r.err.find(path), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << says << " | " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  // Command-line pairs and options.
  const std::vector<std::vector<std::string>> bad_args = {
      {"--right", "1,2", "--right-normal", "1,0,0", "--left", "0,0,0", "--left-normal", "1,0,0"},
      {"--right", "1,0,0", "--right-normal", "0,0,0", "--left", "0,0,0", "--left-normal", "1,0,0"},
      {"--right", "1,0,0"},
      {"--person", "alien-p50", "--right", "1,0,0", "--right-normal", "1,0,0", "--left", "0,0,0", "--left-normal", "1,0,0"},
      {"--density", "-3", "--right", "1,0,0", "--right-normal", "1,0,0", "--left", "0,0,0", "--left-normal", "1,0,0"},
      {"--hold-height", "high", "--right", "1,0,0", "--right-normal", "1,0,0", "--left", "0,0,0", "--left-normal", "1,0,0"},
      {"--grasps", dir_.path("missing.json")},
  };
  for (auto args : bad_args) {
    args.insert(args.begin(), {box, "--unit", "mm"});
    const auto r = comfort(args);
    EXPECT_EQ(r.exit_code, 2) << args[3] << " " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  // An open mesh has no volume: its mass must be given.
  const std::string open = write_text(dir_, "open.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  const std::vector<std::string> pair = {"--right", "1,0,0", "--right-normal", "1,0,0", "--left", "0,0,0", "--left-normal", "-1,0,0"};
  std::vector<std::string> args = {open};
  args.insert(args.end(), pair.begin(), pair.end());
  auto r = comfort(args);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--mass"), std::string::npos) << r.err;
  args.insert(args.end(), {"--mass", "2"});
  r = comfort(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

}  // namespace
}  // namespace prehend
