// The CAD reader (STEP, IGES, BRep through Open CASCADE). Parts are built here with
// BRepPrimAPI and booleans, written with Open CASCADE's own writers and read back; the exact
// reference is BRepGProp on the part that was written.
#include "../../src/io/readers.h"

#include "prehend/error.h"
#include "prehend/geometry/mass_properties.h"
#include "prehend/io/read_model.h"

#include <BRepAdaptor_Curve.hxx>
#include <BRepAlgoAPI_Cut.hxx>
#include <BRepAlgoAPI_Fuse.hxx>
#include <BRepBndLib.hxx>
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakeVertex.hxx>
#include <BRepBuilderAPI_Transform.hxx>
#include <BRepFilletAPI_MakeFillet.hxx>
#include <BRepGProp.hxx>
#include <BRepMesh_IncrementalMesh.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepTools.hxx>
#include <BRep_Builder.hxx>
#include <Bnd_Box.hxx>
#include <GProp_GProps.hxx>
#include <IGESControl_Controller.hxx>
#include <IGESControl_Writer.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_Printer.hxx>
#include <STEPControl_Controller.hxx>
#include <STEPControl_Writer.hxx>
#include <StlAPI_Writer.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <gp_Pln.hxx>
#include <gp_Trsf.hxx>

#include <gtest/gtest.h>

#include <unistd.h>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

namespace fs = std::filesystem;
using prehend::InputError;
using prehend::geometry::mass_properties;
using prehend::geometry::Vec3;
using prehend::io::ReadOptions;
using prehend::io::detail::RawModel;
using prehend::io::detail::read_cad;

namespace {

// A temporary folder per test, removed afterwards.
class CadTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // The writers below report through Open CASCADE's messenger; keep the test log readable.
    Message::DefaultMessenger()->RemovePrinters(STANDARD_TYPE(Message_Printer));
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("prehend_cad_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

// A bottle-like part in millimetres: a filleted body, a neck and a bore down the neck, off the
// origin so that the centroid means something. About 50 x 50 x 85 mm.
TopoDS_Shape make_bottle() {
  const gp_Pnt base(10.0, -5.0, 3.0);
  TopoDS_Shape body = BRepPrimAPI_MakeCylinder(gp_Ax2(base, gp::DZ()), 25.0, 70.0).Shape();
  BRepFilletAPI_MakeFillet fillet(body);
  for (TopExp_Explorer e(body, TopAbs_EDGE); e.More(); e.Next()) {
    const BRepAdaptor_Curve curve(TopoDS::Edge(e.Current()));
    if (curve.GetType() == GeomAbs_Circle) fillet.Add(4.0, TopoDS::Edge(e.Current()));
  }
  body = fillet.Shape();
  const TopoDS_Shape neck =
      BRepPrimAPI_MakeCylinder(gp_Ax2(base.Translated(gp_Vec(0, 0, 69.0)), gp::DZ()), 8.0, 16.0)
          .Shape();
  const TopoDS_Shape bore =
      BRepPrimAPI_MakeCylinder(gp_Ax2(base.Translated(gp_Vec(0, 0, 50.0)), gp::DZ()), 5.0, 40.0)
          .Shape();
  return BRepAlgoAPI_Cut(BRepAlgoAPI_Fuse(body, neck).Shape(), bore).Shape();
}

struct Exact {
  double volume;
  Vec3 centroid;
};
Exact exact_properties(const TopoDS_Shape& shape) {
  GProp_GProps props;
  BRepGProp::VolumeProperties(shape, props);
  const gp_Pnt c = props.CentreOfMass();
  return {props.Mass(), Vec3(c.X(), c.Y(), c.Z())};
}

// STEP writer: Open CASCADE 7.6 scales by the write.step.unit that was set when the writer was
// constructed (setting it after construction labels the file with the new unit but scales by the
// old one), so the unit is set first. The shape is in millimetres.
void write_step(const TopoDS_Shape& shape, const std::string& path, const char* unit = "MM") {
  STEPControl_Controller::Init();
  ASSERT_TRUE(Interface_Static::SetCVal("write.step.unit", unit));
  STEPControl_Writer writer;
  ASSERT_EQ(writer.Transfer(shape, STEPControl_AsIs), IFSelect_RetDone);
  ASSERT_EQ(writer.Write(path.c_str()), IFSelect_RetDone);
}

// IGES writer: brep_mode 0 writes trimmed surfaces (faces), 1 writes MSBO solids.
void write_iges(const TopoDS_Shape& shape, const std::string& path, int brep_mode) {
  IGESControl_Controller::Init();
  IGESControl_Writer writer("MM", brep_mode);
  ASSERT_TRUE(writer.AddShape(shape));
  writer.ComputeModel();
  ASSERT_TRUE(writer.Write(path.c_str()));
}

void write_stl(const TopoDS_Shape& shape, const std::string& path, double deflection_rel) {
  Bnd_Box box;
  BRepBndLib::Add(shape, box);
  BRepTools::Clean(shape);
  BRepMesh_IncrementalMesh(shape, deflection_rel * std::sqrt(box.SquareExtent()), Standard_False,
                           0.35, Standard_True);
  StlAPI_Writer writer;
  ASSERT_TRUE(writer.Write(shape, path.c_str()));
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

double mesh_volume(const RawModel& raw) {
  // The signed-volume sum needs no welding: a soup of consistently oriented faces will do.
  return mass_properties(raw.mesh, true).volume_m3;
}

}  // namespace

TEST_F(CadTest, StepMatchesExactMassPropertiesOfThePart) {
  const TopoDS_Shape bottle = make_bottle();
  const Exact exact = exact_properties(bottle);
  write_step(bottle, file("bottle.step"));

  const RawModel raw = read_cad(file("bottle.step"), "step", {});
  EXPECT_EQ(raw.format, "step");
  EXPECT_EQ(raw.solids, 1u);
  EXPECT_TRUE(raw.warnings.empty());
  ASSERT_TRUE(raw.file_unit.has_value());
  EXPECT_EQ(*raw.file_unit, "mm");
  ASSERT_TRUE(raw.metres_per_coordinate.has_value());
  EXPECT_DOUBLE_EQ(*raw.metres_per_coordinate, 1e-3);

  // Chords at deflection 1e-3 x diagonal (~0.1 mm) on radii >= 5 mm lose well under 1 %.
  const auto props = mass_properties(raw.mesh, true);
  EXPECT_GT(props.volume_m3, 0.0) << "faces must come out outward-oriented";
  EXPECT_NEAR(props.volume_m3, exact.volume, 0.01 * exact.volume);
  EXPECT_LT((props.centroid_m - exact.centroid).norm(), 0.2);  // mm
}

TEST_F(CadTest, StepAndStlExportedFromItAgreeThroughReadModel) {
  const TopoDS_Shape bottle = make_bottle();
  const Exact exact = exact_properties(bottle);
  write_step(bottle, file("bottle.step"));
  write_stl(bottle, file("bottle.stl"), 1e-3);

  const auto step = prehend::io::read_model(file("bottle.step"));
  ReadOptions stl_options;
  stl_options.unit = "mm";
  const auto stl = prehend::io::read_model(file("bottle.stl"), stl_options);

  EXPECT_EQ(step.format, "step");
  EXPECT_EQ(step.unit, "mm");
  EXPECT_TRUE(step.unit_from_file);
  EXPECT_EQ(step.solids, 1u);
  ASSERT_TRUE(step.repair.has_value());
  EXPECT_TRUE(step.repair->closed) << "a solid must weld into a closed mesh";
  ASSERT_TRUE(stl.repair.has_value());
  EXPECT_TRUE(stl.repair->closed);

  const auto a = mass_properties(step.mesh, step.repair->closed);
  const auto b = mass_properties(stl.mesh, stl.repair->closed);
  const double exact_m3 = exact.volume * 1e-9;
  const Vec3 exact_centroid_m = exact.centroid * 1e-3;
  EXPECT_NEAR(a.volume_m3, b.volume_m3, 2e-3 * exact_m3);
  EXPECT_NEAR(a.volume_m3, exact_m3, 1e-2 * exact_m3);
  EXPECT_NEAR(b.volume_m3, exact_m3, 1e-2 * exact_m3);
  EXPECT_LT((a.centroid_m - b.centroid_m).norm(), 1e-4);  // 0.1 mm
  EXPECT_LT((a.centroid_m - exact_centroid_m).norm(), 2e-4);
}

TEST_F(CadTest, SamePartInMillimetresInchesAndMetresGivesTheSameMetres) {
  const TopoDS_Shape bottle = make_bottle();
  const double exact_m3 = exact_properties(bottle).volume * 1e-9;
  struct Case {
    const char* step_unit;
    const char* unit;
  };
  std::vector<prehend::io::Model> models;
  for (const Case& c : {Case{"MM", "mm"}, Case{"INCH", "in"}, Case{"M", "m"}}) {
    const std::string path = file(std::string("bottle_") + c.step_unit + ".step");
    write_step(bottle, path, c.step_unit);

    const RawModel raw = read_cad(path, "step", {});
    ASSERT_TRUE(raw.file_unit.has_value());
    EXPECT_EQ(*raw.file_unit, c.unit);
    ASSERT_TRUE(raw.metres_per_coordinate.has_value());
    // Whatever the file's unit, the coordinates come back in millimetres.
    EXPECT_NEAR(mesh_volume(raw) * std::pow(*raw.metres_per_coordinate, 3), exact_m3,
                1e-2 * exact_m3)
        << c.step_unit;

    models.push_back(prehend::io::read_model(path));
    EXPECT_EQ(models.back().unit, c.unit);
    EXPECT_TRUE(models.back().unit_from_file);
  }
  const auto ref = mass_properties(models[0].mesh, true);
  EXPECT_NEAR(ref.volume_m3, exact_m3, 1e-2 * exact_m3);
  for (std::size_t i = 1; i < models.size(); ++i) {
    const auto p = mass_properties(models[i].mesh, true);
    EXPECT_NEAR(p.volume_m3, ref.volume_m3, 1e-6 * ref.volume_m3) << models[i].unit;
    EXPECT_LT((p.centroid_m - ref.centroid_m).norm(), 1e-9) << models[i].unit;
  }
}

TEST_F(CadTest, AssemblyOfTwoSolidsReadsAsOneObject) {
  const TopoDS_Shape bottle = make_bottle();
  const TopoDS_Shape box = BRepPrimAPI_MakeBox(gp_Pnt(100, 0, 0), 20.0, 30.0, 40.0).Shape();
  TopoDS_Compound assembly;
  BRep_Builder builder;
  builder.MakeCompound(assembly);
  builder.Add(assembly, bottle);
  builder.Add(assembly, box);
  write_step(assembly, file("assembly.step"));

  const RawModel raw = read_cad(file("assembly.step"), "step", {});
  EXPECT_EQ(raw.solids, 2u);
  const double exact = exact_properties(bottle).volume + 20.0 * 30.0 * 40.0;
  EXPECT_NEAR(mesh_volume(raw), exact, 1e-2 * exact);

  const auto model = prehend::io::read_model(file("assembly.step"));
  EXPECT_EQ(model.solids, 2u);
  ASSERT_TRUE(model.repair.has_value());
  EXPECT_EQ(model.repair->shells, 2u);
  EXPECT_NEAR(mass_properties(model.mesh, true).volume_m3, exact * 1e-9, 1e-2 * exact * 1e-9);
}

TEST_F(CadTest, IgesReadsAsSolidOrAsFacesWithAWarning) {
  const TopoDS_Shape bottle = make_bottle();
  const double exact = exact_properties(bottle).volume;

  write_iges(bottle, file("solid.igs"), 1);
  const RawModel solid = read_cad(file("solid.igs"), "iges", {});
  EXPECT_EQ(solid.solids, 1u);
  EXPECT_EQ(solid.file_unit.value_or(""), "mm");
  EXPECT_DOUBLE_EQ(solid.metres_per_coordinate.value_or(0.0), 1e-3);
  EXPECT_NEAR(mesh_volume(solid), exact, 1e-2 * exact);

  write_iges(bottle, file("faces.igs"), 0);
  const RawModel faces = read_cad(file("faces.igs"), "iges", {});
  EXPECT_EQ(faces.solids, 0u);
  ASSERT_EQ(faces.warnings.size(), 1u);
  EXPECT_NE(faces.warnings[0].find("no closed solid"), std::string::npos) << faces.warnings[0];
  // Trimmed surfaces of a closed part still bound it once read_model welds them.
  const auto model = prehend::io::read_model(file("faces.igs"));
  ASSERT_TRUE(model.repair.has_value());
  EXPECT_TRUE(model.repair->closed);
  EXPECT_NEAR(mass_properties(model.mesh, true).volume_m3, exact * 1e-9, 1e-2 * exact * 1e-9);
}

TEST_F(CadTest, BrepCarriesNoUnit) {
  const TopoDS_Shape bottle = make_bottle();
  const double exact = exact_properties(bottle).volume;
  ASSERT_TRUE(BRepTools::Write(bottle, file("bottle.brep").c_str()));

  const RawModel raw = read_cad(file("bottle.brep"), "brep", {});
  EXPECT_EQ(raw.solids, 1u);
  EXPECT_FALSE(raw.file_unit.has_value());
  EXPECT_FALSE(raw.metres_per_coordinate.has_value());
  EXPECT_NEAR(mesh_volume(raw), exact, 1e-2 * exact);

  ReadOptions options;
  options.unit = "mm";
  const auto model = prehend::io::read_model(file("bottle.brep"), options);
  EXPECT_FALSE(model.unit_from_file);
  EXPECT_EQ(model.unit, "mm");
  EXPECT_NEAR(mass_properties(model.mesh, true).volume_m3, exact * 1e-9, 1e-2 * exact * 1e-9);
}

TEST_F(CadTest, BrepWithOnlyAFaceLoadsWithAWarning) {
  const TopoDS_Face face =
      BRepBuilderAPI_MakeFace(gp_Pln(gp_Pnt(0, 0, 0), gp::DZ()), 0.0, 2.0, 0.0, 3.0).Face();
  ASSERT_TRUE(BRepTools::Write(face, file("face.brep").c_str()));

  const RawModel raw = read_cad(file("face.brep"), "brep", {});
  EXPECT_EQ(raw.solids, 0u);
  ASSERT_EQ(raw.warnings.size(), 1u);
  EXPECT_EQ(raw.warnings[0], "no closed solid: 1 faces read as surfaces");
  EXPECT_NEAR(prehend::geometry::surface_area(raw.mesh), 6.0, 1e-9);
  for (std::size_t t = 0; t < raw.mesh.num_triangles(); ++t)
    EXPECT_GT(prehend::geometry::triangle_normal(raw.mesh, t).z(), 0.99);  // the face's normal
}

TEST_F(CadTest, StepWithoutSolidOrSurfaceIsAnInputError) {
  // Only curves and points.
  TopoDS_Compound wires;
  BRep_Builder builder;
  builder.MakeCompound(wires);
  builder.Add(wires, BRepBuilderAPI_MakeEdge(gp_Pnt(0, 0, 0), gp_Pnt(1, 0, 0)).Edge());
  builder.Add(wires, BRepBuilderAPI_MakeVertex(gp_Pnt(0, 2, 0)).Vertex());
  write_step(wires, file("curves.step"));

  // A valid header with an empty DATA section.
  write_bytes(file("empty.step"),
              "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION(('empty'),'2;1');\n"
              "FILE_NAME('empty.step','2024-01-01T00:00:00',(''),(''),'','','');\n"
              "FILE_SCHEMA(('AUTOMOTIVE_DESIGN { 1 0 10303 214 1 1 1 1 }'));\nENDSEC;\n"
              "DATA;\nENDSEC;\nEND-ISO-10303-21;\n");

  for (const char* name : {"curves.step", "empty.step"}) {
    try {
      (void)read_cad(file(name), "step", {});
      ADD_FAILURE() << name << " was read";
    } catch (const InputError& e) {
      EXPECT_EQ(e.source(), file(name));
      EXPECT_EQ(e.problem(), "no solid or surface in the file") << name;
    }
  }
}

TEST_F(CadTest, GarbageBytesAreAnInputErrorNotACrash) {
  std::mt19937 rng(20240611);
  std::uniform_int_distribution<int> byte(0, 255);
  std::string noise(20000, '\0');
  for (char& c : noise) c = static_cast<char>(byte(rng));

  // Half a real STEP file, and text that starts like each format and then goes wrong.
  write_step(make_bottle(), file("whole.step"));
  std::string whole;
  {
    std::ifstream in(file("whole.step"), std::ios::binary);
    whole.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"noise.step", noise},
      {"noise.igs", noise},
      {"noise.brep", noise},
      {"text.step", "ISO-10303-21;\nHEADER;\n#1 = ((((;\n" + noise.substr(0, 500)},
      {"text.igs", std::string(72, ' ') + "S      1\n" + noise.substr(0, 500)},
      {"text.brep",
       "DBRep_DrawableShape\n\nCASCADE Topology V1, (c) Matra-Datavision\n" + noise.substr(0, 500)},
      {"half.step", whole.substr(0, whole.size() / 2)},
  };
  for (const auto& [name, bytes] : cases) {
    write_bytes(file(name), bytes);
    const std::string format = name.ends_with(".step")  ? "step"
                               : name.ends_with(".igs") ? "iges"
                                                        : "brep";
    const auto start = std::chrono::steady_clock::now();
    try {
      const RawModel raw = read_cad(file(name), format, {});
      // A truncated file may still hold whole faces; then they must be real triangles.
      EXPECT_EQ(name, "half.step") << "garbage was read as a model";
      EXPECT_FALSE(raw.mesh.empty());
    } catch (const InputError& e) {
      EXPECT_EQ(e.source(), file(name));
      EXPECT_FALSE(e.problem().empty());
    }
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(20)) << name;
  }
  EXPECT_THROW((void)read_cad(file("missing.step"), "step", {}), InputError);
  write_bytes(file("zero.step"), "");
  EXPECT_THROW((void)read_cad(file("zero.step"), "step", {}), InputError);
}

// Damaged files: Open CASCADE dereferences null handles on some (the reader runs it in a child
// process for that). Seeded byte flips, digit changes and truncations of real files: each must
// load or be an InputError, never crash or hang the caller.
TEST_F(CadTest, DamagedFilesAreInputErrorsNotCrashes) {
  const TopoDS_Shape bottle = make_bottle();
  write_step(bottle, file("bottle.step"));
  write_iges(bottle, file("bottle.igs"), 1);
  ASSERT_TRUE(BRepTools::Write(bottle, file("bottle.brep").c_str()));
  std::mt19937 rng(7);
  int errors = 0, crashes = 0, loaded = 0;
  for (const char* name : {"bottle.step", "bottle.igs", "bottle.brep"}) {
    std::string original;
    {
      std::ifstream in(file(name), std::ios::binary);
      original.assign(std::istreambuf_iterator<char>(in), {});
    }
    const std::string format = fs::path(name).extension() == ".step"  ? "step"
                               : fs::path(name).extension() == ".igs" ? "iges"
                                                                      : "brep";
    for (int variant = 0; variant < 12; ++variant) {
      std::string bytes = original;
      std::uniform_int_distribution<std::size_t> at(0, bytes.size() - 1);
      if (variant % 3 == 0) {
        bytes.resize(at(rng));
      } else {
        const int changes = 1 + static_cast<int>(at(rng) % 30);
        for (int i = 0; i < changes; ++i) {
          const std::size_t k = at(rng);
          if (variant % 3 == 1 || std::isdigit(static_cast<unsigned char>(bytes[k])))
            bytes[k] = variant % 3 == 1 ? static_cast<char>(rng() & 0xff)
                                        : static_cast<char>('0' + rng() % 10);
        }
      }
      const std::string damaged = file("damaged_" + std::to_string(variant) + "_" + name);
      write_bytes(damaged, bytes);
      const auto start = std::chrono::steady_clock::now();
      try {
        const RawModel raw = read_cad(damaged, format, {});
        EXPECT_FALSE(raw.mesh.empty()) << damaged;
        ++loaded;
      } catch (const InputError& e) {
        EXPECT_EQ(e.source(), damaged);
        ++(e.problem().find("crashed") != std::string::npos ? crashes : errors);
      }
      EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(45)) << damaged;
    }
  }
  RecordProperty("loaded", loaded);
  RecordProperty("input_errors", errors);
  RecordProperty("crashes_caught", crashes);
}

TEST_F(CadTest, DeflectionIsRelativeToSize) {
  const TopoDS_Shape bottle = make_bottle();
  gp_Trsf scale;
  scale.SetScale(gp_Pnt(0, 0, 0), 1000.0);
  const TopoDS_Shape big = BRepBuilderAPI_Transform(bottle, scale, Standard_True).Shape();
  ASSERT_TRUE(BRepTools::Write(bottle, file("small.brep").c_str()));
  ASSERT_TRUE(BRepTools::Write(big, file("big.brep").c_str()));

  for (double deflection_rel : {1e-2, 1e-3}) {
    ReadOptions options;
    options.deflection_rel = deflection_rel;
    const RawModel small = read_cad(file("small.brep"), "brep", options);
    const RawModel large = read_cad(file("big.brep"), "brep", options);
    const double n = static_cast<double>(small.mesh.num_triangles());
    EXPECT_NEAR(static_cast<double>(large.mesh.num_triangles()), n, 0.05 * n) << deflection_rel;
    EXPECT_NEAR(mesh_volume(large), mesh_volume(small) * 1e9, 1e-3 * mesh_volume(small) * 1e9);
  }
  // And a finer deflection gives more triangles.
  ReadOptions coarse, fine;
  coarse.deflection_rel = 1e-2;
  fine.deflection_rel = 1e-4;
  EXPECT_GT(read_cad(file("small.brep"), "brep", fine).mesh.num_triangles(),
            2 * read_cad(file("small.brep"), "brep", coarse).mesh.num_triangles());
}

TEST_F(CadTest, BadTessellationOptionsAreInputErrors) {
  ASSERT_TRUE(BRepTools::Write(make_bottle(), file("bottle.brep").c_str()));
  ReadOptions zero, nan_angle;
  zero.deflection_rel = 0.0;
  nan_angle.angular_deflection_rad = std::nan("");
  EXPECT_THROW((void)read_cad(file("bottle.brep"), "brep", zero), InputError);
  EXPECT_THROW((void)read_cad(file("bottle.brep"), "brep", nan_angle), InputError);
}
