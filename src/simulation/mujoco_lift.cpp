// The only file that sees MuJoCo (its C API): the lift test of include/prehend/simulation/lift.h.
// The MJCF model is written to a string and loaded from MuJoCo's virtual file system.
#include "prehend/simulation/lift.h"

#include "prehend/error.h"
#include "prehend/geometry/bvh.h"
#include "prehend/geometry/random.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <set>
#include <array>
#include <sstream>
#include <vector>

#include <mujoco/mujoco.h>

namespace prehend::simulation {
namespace {

using geometry::Vec3;

std::string v3(const Vec3& v) {
  std::ostringstream s;
  s.precision(10);
  s << v.x() << " " << v.y() << " " << v.z();
  return s.str();
}
std::string quat(const Eigen::Quaterniond& q0) {
  const Eigen::Quaterniond q = q0.normalized();
  std::ostringstream s;
  s.precision(12);
  s << q.w() << " " << q.x() << " " << q.y() << " " << q.z();
  return s.str();
}
Eigen::Quaterniond about_z(double a) { return Eigen::Quaterniond(Eigen::AngleAxisd(a, Vec3::UnitZ())); }
Eigen::Quaterniond about_x(double a) { return Eigen::Quaterniond(Eigen::AngleAxisd(a, Vec3::UnitX())); }

// The object's collision pieces: vertex lists whose convex hulls MuJoCo builds. The triangles
// are clustered by k-means on their centroid and their normal (scaled by a tenth of the
// diagonal), so a piece is a patch of nearly one direction: its hull stays close to the surface
// and does not bridge a handle's hole or a cavity. Each patch is thickened inwards (its hull has
// volume), and its vertices are thinned to one per cell of a grid of 1/80 of the diagonal (the
// hull moves by less than a cell; MuJoCo's hull collisions slow down with many vertices). A
// cluster's parts that do not touch become pieces of their own.
// How far a piece's vertices spread across their best-fit plane: a concave patch's hull bridges
// the object's hollow by up to this much, a convex one's cuts into the solid by as much.
double thickness_m(const geometry::TriangleMesh& mesh, const std::vector<std::size_t>& tris) {
  Vec3 mean = Vec3::Zero();
  for (std::size_t t : tris)
    for (int i = 0; i < 3; ++i) mean += mesh.vertices[mesh.triangles[t][i]];
  mean /= 3.0 * static_cast<double>(tris.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t t : tris)
    for (int i = 0; i < 3; ++i) {
      const Vec3 d = mesh.vertices[mesh.triangles[t][i]] - mean;
      cov += d * d.transpose();
    }
  const Vec3 n = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(0);
  double lo = 1e300, hi = -1e300;
  for (std::size_t t : tris)
    for (int i = 0; i < 3; ++i) {
      const double h = (mesh.vertices[mesh.triangles[t][i]] - mean).dot(n);
      lo = std::min(lo, h), hi = std::max(hi, h);
    }
  return hi - lo;
}

// Splits every piece thicker than kMaxThickness in two (2-means of its triangles' centroids,
// started from its two most distant triangles) until all are thin or there are kMaxPieces:
// a ladder's rung and rail facing one way, or a handle's inner arc, stop being one hull.
void split_thick_pieces(const geometry::TriangleMesh& mesh, std::vector<long>& piece_of, long& count) {
  constexpr double kMaxThickness = 0.004;
  constexpr long kMaxPieces = 128;
  std::vector<std::vector<std::size_t>> groups(static_cast<std::size_t>(count));
  for (std::size_t t = 0; t < piece_of.size(); ++t) groups[static_cast<std::size_t>(piece_of[t])].push_back(t);
  auto centroid = [&](std::size_t t) {
    const auto& tr = mesh.triangles[t];
    return Vec3((mesh.vertices[tr[0]] + mesh.vertices[tr[1]] + mesh.vertices[tr[2]]) / 3.0);
  };
  for (std::size_t g = 0; g < groups.size() && static_cast<long>(groups.size()) < kMaxPieces; ++g) {
    while (groups[g].size() > 1 && static_cast<long>(groups.size()) < kMaxPieces &&
           thickness_m(mesh, groups[g]) > kMaxThickness) {
      const std::vector<std::size_t> tris = groups[g];
      auto farthest = [&](const Vec3& from) {
        std::size_t best = tris[0];
        for (std::size_t t : tris)
          if ((centroid(t) - from).squaredNorm() > (centroid(best) - from).squaredNorm()) best = t;
        return centroid(best);
      };
      Vec3 a = farthest(centroid(tris[0])), b = farthest(a);
      std::vector<std::size_t> left, right;
      for (int iter = 0; iter < 6; ++iter) {
        left.clear(), right.clear();
        Vec3 sa = Vec3::Zero(), sb = Vec3::Zero();
        for (std::size_t t : tris) {
          const Vec3 c = centroid(t);
          if ((c - a).squaredNorm() <= (c - b).squaredNorm()) left.push_back(t), sa += c;
          else right.push_back(t), sb += c;
        }
        if (left.empty() || right.empty()) break;
        a = sa / static_cast<double>(left.size()), b = sb / static_cast<double>(right.size());
      }
      if (left.empty() || right.empty()) break;
      groups[g] = std::move(left);
      groups.push_back(std::move(right));
    }
  }
  count = static_cast<long>(groups.size());
  for (std::size_t g = 0; g < groups.size(); ++g)
    for (std::size_t t : groups[g]) piece_of[t] = static_cast<long>(g);
}

std::vector<std::vector<Vec3>> pieces(const geometry::TriangleMesh& mesh, int k, std::uint64_t seed) {
  if (k <= 1) return {mesh.vertices};
  const std::size_t nt = mesh.num_triangles();
  Vec3 lo = mesh.vertices[0], hi = lo;
  for (const Vec3& v : mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const double diagonal = std::max((hi - lo).norm(), 1e-9);
  const double normal_weight = 0.1 * diagonal;
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  std::vector<Vec6> feature(nt);
  std::vector<Vec3> normal(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tr = mesh.triangles[t];
    normal[t] = geometry::triangle_normal(mesh, t);
    feature[t] << (mesh.vertices[tr[0]] + mesh.vertices[tr[1]] + mesh.vertices[tr[2]]) / 3.0,
        normal_weight * normal[t];
  }
  geometry::Random rng(seed);
  const int kk = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(k), nt));
  std::vector<Vec6> centre(kk);
  for (int c = 0; c < kk; ++c) centre[c] = feature[rng.index(nt)];
  std::vector<int> label(nt, 0);
  for (int iter = 0; iter < 15; ++iter) {
    for (std::size_t t = 0; t < nt; ++t) {
      double best = 1e300;
      for (int c = 0; c < kk; ++c) {
        const double d = (feature[t] - centre[c]).squaredNorm();
        if (d < best) best = d, label[t] = c;
      }
    }
    std::vector<Vec6> sum(kk, Vec6::Zero());
    std::vector<int> count(kk, 0);
    for (std::size_t t = 0; t < nt; ++t) sum[label[t]] += feature[t], ++count[label[t]];
    for (int c = 0; c < kk; ++c)
      if (count[c] > 0) centre[c] = sum[c] / count[c];
  }
  // A cluster can hold patches that do not touch (a ladder's rungs facing one way): each
  // connected part (triangles sharing a vertex) becomes a piece of its own, so no hull bridges
  // the gap between them.
  std::vector<std::size_t> parent(nt);
  for (std::size_t t = 0; t < nt; ++t) parent[t] = t;
  auto root = [&](std::size_t t) {
    while (parent[t] != t) t = parent[t] = parent[parent[t]];
    return t;
  };
  std::vector<std::vector<std::size_t>> at_vertex(mesh.vertices.size());
  for (std::size_t t = 0; t < nt; ++t)
    for (int i = 0; i < 3; ++i) at_vertex[mesh.triangles[t][i]].push_back(t);
  for (const auto& ts : at_vertex)
    for (std::size_t i = 1; i < ts.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (label[ts[i]] == label[ts[j]]) parent[root(ts[i])] = root(ts[j]);
  std::vector<long> piece_of(nt, -1);
  long pieces_made = 0;
  for (std::size_t t = 0; t < nt; ++t) {
    const std::size_t r = root(t);
    if (piece_of[r] < 0) piece_of[r] = pieces_made++;
    piece_of[t] = piece_of[r];
  }
  split_thick_pieces(mesh, piece_of, pieces_made);
  // Each patch is thickened inwards by up to kThick, less where the object is thinner (a ray
  // from each triangle inwards: 90 % of the way to the opposite surface), so a shell is solid
  // enough that a squeezing pad does not pass through it, and never sticks out the other side.
  constexpr double kThick = 0.010;
  const geometry::TriangleBvh bvh(mesh);
  std::vector<double> depth(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    const Vec3 c = feature[t].head<3>();
    const geometry::RayHit hit = bvh.intersect(c - 1e-6 * normal[t], -normal[t], kThick / 0.9);
    depth[t] = hit.hit ? std::max(0.9 * hit.t, 2e-4) : kThick;
  }
  const double cell = diagonal / 80;
  std::vector<std::vector<Vec3>> out(static_cast<std::size_t>(pieces_made));
  std::vector<std::set<std::array<long, 4>>> taken(out.size());
  auto add = [&](std::size_t c, const Vec3& v, long layer) {  // the surface and the inner layer
    const std::array<long, 4> key{std::lround(v.x() / cell), std::lround(v.y() / cell), std::lround(v.z() / cell), layer};
    if (taken[c].insert(key).second) out[c].push_back(v);
  };
  for (std::size_t t = 0; t < nt; ++t) {
    for (int i = 0; i < 3; ++i) {
      const Vec3& v = mesh.vertices[mesh.triangles[t][i]];
      add(static_cast<std::size_t>(piece_of[t]), v, 0);
      add(static_cast<std::size_t>(piece_of[t]), v - depth[t] * normal[t], 1);
    }
  }
  std::erase_if(out, [](const std::vector<Vec3>& p) { return p.size() < 6; });
  return out;
}

struct Scene {
  std::ostringstream xml;
  Vec3 com = Vec3::Zero();
  long contact_bound = 0;  // the most contacts the model can make at once (size_marker)
};

// MuJoCo 2.2's contact buffer defaults to 100 contacts and its constraint rows to 500; past them
// contacts are dropped with a warning ("Pre-allocated contact buffer is full", seen in session
// 5's study) and the verdict is computed without them. The bound from the model: every convex
// piece can touch every hand geom (one contact per convex pair: MuJoCo's convex-convex collision
// gives one) and the table (kPlaneContacts), every hand geom the table too. MuJoCo 2.2 allocates
// its constraint matrices as rows x rows (efc_AR), so the bound itself (2,228 contacts, 8,900
// rows, 0.9 GB, for 128 pieces and the BH8) cannot be allocated: sized_run starts from
// kFirstBuffer contacts and doubles the buffer while contacts were dropped, up to kMaxBuffer; a
// verdict is only ever taken from a run that dropped nothing.
constexpr long kPlaneContacts = 4;
constexpr long kFirstBuffer = 256;
constexpr long kMaxBuffer = 1024;
constexpr const char* kSizeMarker = "<!--size-->";
long contact_bound(long pieces, int hand_geoms) {
  return pieces * (hand_geoms + kPlaneContacts) + hand_geoms * kPlaneContacts;
}
std::string size_xml(long contacts) {
  // A row per dimension of each contact (condim 4) plus the equality and joint-limit rows.
  return "<size nconmax=\"" + std::to_string(contacts) + "\" njmax=\"" + std::to_string(4 * contacts + 32) + "\"/>";
}

// MuJoCo's soft contacts let a grip creep under a load well inside the friction cone, at a rate
// that falls as the friction constraints' impedance ratio rises (MuJoCo's impratio: above 1 the
// friction forces are "harder" than the normal ones, which prevents slip without raising the
// friction coefficient). Session 9: a 30 cm bar pinched 2 cm from its centre of mass (a gravity
// torque of 0.06 N m against the pads' 0.2 N m of torsional friction alone, so Coulomb friction
// holds it still) turned 4.8 deg in the pads at impratio 5 (sessions 5-8), 1.3 at 20, 0.25 at
// 100; the study's mug and hammer pinches kept turning through the hold. 100 is a choice (the
// value MuJoCo Menagerie's quadrupeds use against foot slip, mujoco_menagerie issue 45).
constexpr double kImpRatio = 100;

// Asset, table and free object; the hand (with `hand_geoms` geoms) is appended by the caller.
void object_xml(Scene& s, const geometry::TriangleMesh& mesh, const LiftOptions& o, int hand_geoms) {
  const Vec3 up = o.up.normalized();
  Vec3 lo = mesh.vertices[0], hi = mesh.vertices[0];
  for (const Vec3& v : mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  double lowest = 1e300;
  for (const Vec3& v : mesh.vertices) lowest = std::min(lowest, v.dot(up));
  // Centre of mass: the solid's if the mesh is closed (signed volume), else the box centre.
  double vol = 0;
  Vec3 c = Vec3::Zero();
  for (const auto& t : mesh.triangles) {
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &d = mesh.vertices[t[2]];
    const double v6 = a.dot(b.cross(d));
    vol += v6;
    c += v6 * (a + b + d);
  }
  s.com = std::abs(vol) > 1e-12 ? Vec3(c / (4 * vol)) : Vec3(0.5 * (lo + hi));
  const Vec3 e = hi - lo;  // inertia of the bounding box as a solid (an approximation)
  const double m = o.object_mass_kg;
  const Vec3 inertia(m / 12 * (e.y() * e.y() + e.z() * e.z()), m / 12 * (e.x() * e.x() + e.z() * e.z()),
                     m / 12 * (e.x() * e.x() + e.y() * e.y()));
  const auto parts = pieces(mesh, o.convex_pieces, o.seed);
  PREHEND_CHECK(!parts.empty(), "no collision piece for the object");
  const Vec3 g = -o.gravity_mps2 * up;
  s.xml.precision(10);
  s.xml << "<mujoco model=\"lift\">\n<compiler angle=\"radian\" inertiafromgeom=\"auto\"/>\n"
        << "<option timestep=\"" << o.timestep_s << "\" gravity=\"" << v3(g)
        << "\" cone=\"elliptic\" impratio=\"" << kImpRatio << "\"/>\n"
        << kSizeMarker << "\n<asset>\n";
  s.contact_bound = contact_bound(static_cast<long>(parts.size()), hand_geoms);
  for (std::size_t p = 0; p < parts.size(); ++p) {
    s.xml << "<mesh name=\"piece" << p << "\" vertex=\"";
    for (const Vec3& v : parts[p]) s.xml << v3(v) << " ";
    s.xml << "\"/>\n";
  }
  s.xml << "</asset>\n<worldbody>\n";
  s.xml << "<geom name=\"table\" type=\"plane\" size=\"2 2 0.01\" pos=\"" << v3(lowest * up)
        << "\" zaxis=\"" << v3(up) << "\" contype=\"0\" conaffinity=\"3\"/>\n";  // object and hand
  s.xml << "<body name=\"object\">\n<freejoint/>\n<inertial pos=\"" << v3(s.com) << "\" mass=\"" << m
        << "\" diaginertia=\"" << v3(inertia.cwiseMax(1e-7)) << "\"/>\n";
  for (std::size_t p = 0; p < parts.size(); ++p)
    s.xml << "<geom type=\"mesh\" mesh=\"piece" << p << "\" contype=\"2\" conaffinity=\"1\" friction=\""
          << o.friction << " 0.005 0.0001\" condim=\"4\"/>\n";
  s.xml << "</body>\n";
}

// Hand geoms: contacts with the object only, stiff (time constant 2 timesteps): the fingers are
// light and their drives strong, and MuJoCo's contact stiffness scales with the effective mass.
constexpr const char* kHandGeom = "contype=\"1\" conaffinity=\"0\" condim=\"4\" solref=\"0.004 1\" ";

// The hand moves on three world-axis slides driven by stiff position servos (the arm), so the
// lift carries the object by friction at real contact velocities (a mocap body would teleport).
std::string hand_slides() {
  // The axes are the hand frame's (MuJoCo: the body's local frame); the hand does not turn, so
  // simulate() drives them with the lift expressed in the hand frame.
  std::string x;
  const char* axes[3] = {"1 0 0", "0 1 0", "0 0 1"};
  for (int i = 0; i < 3; ++i)
    x += "<joint name=\"arm" + std::to_string(i) + "\" type=\"slide\" axis=\"" + axes[i] +
         "\" damping=\"200\"/>\n";
  return x;
}
std::string hand_actuators() {
  std::string x;
  for (int i = 0; i < 3; ++i)
    x += "<position joint=\"arm" + std::to_string(i) + "\" kp=\"40000\" forcelimited=\"true\" "
         "forcerange=\"-2000 2000\"/>\n";
  return x;
}

struct Run {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  ~Run() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
};

void load(Run& run, const std::string& xml) {
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  PREHEND_CHECK(mj_makeEmptyFileVFS(vfs.get(), "lift.xml", static_cast<int>(xml.size())) == 0,
                "MuJoCo VFS: cannot make the model file");
  const int i = mj_findFileVFS(vfs.get(), "lift.xml");
  std::memcpy(vfs->filedata[i], xml.data(), xml.size());
  char error[1000] = "";
  run.m = mj_loadXML("lift.xml", vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  PREHEND_CHECK(run.m != nullptr, std::string("MuJoCo could not load the lift model: ") + error);
  run.d = mj_makeData(run.m);
}

// Loads `xml` with the contact buffer in place of kSizeMarker and runs `go` on it; while the run
// dropped contacts and the buffer is below the model's bound and kMaxBuffer, again with twice the
// buffer (the simulation is deterministic, so a rerun differs only by the contacts kept).
template <class Go>
LiftResult sized_run(const Scene& s, Go go) {
  std::string xml = s.xml.str();
  const std::size_t at = xml.find(kSizeMarker);
  PREHEND_CHECK(at != std::string::npos, "the lift model has no size marker");
  long buffer = std::min(s.contact_bound, kFirstBuffer);
  for (;;) {
    std::string sized = xml;
    sized.replace(at, std::strlen(kSizeMarker), size_xml(buffer));
    Run run;
    load(run, sized);
    LiftResult r = go(run);
    if (r.contacts_dropped == 0 || buffer >= std::min(s.contact_bound, kMaxBuffer)) return r;
    buffer = std::min({2 * buffer, s.contact_bound, kMaxBuffer});
  }
}

// Close, lift and hold; the mocap hand moves along up.
// ratchets: (actuator, qpos address) pairs whose target follows the joint's largest value so
// far (a non-backdrivable drive: the joint closes but does not open).
// ramps: closing targets that move from `from` towards `to` at `speed` per second (the joint's
// velocity limit): a gripper closes at its rated speed until the object stops it, then presses
// with its force limit. Session 8: driven straight to the closed target, the pads reached 3-4 m/s
// (20 N on a light finger, 5 N s/m damping) and knocked a standing hammer over as they hit it.
struct Ramp {
  int actuator;
  double from, to, speed;
  [[nodiscard]] double at(double t) const {
    const double travel = std::min(std::abs(to - from), speed * std::max(t, 0.0));
    return from + (to > from ? travel : -travel);
  }
};


// Where the object is relative to the hand: its centre of mass in the hand frame and its
// orientation (world; the hand does not turn, so a change of it is a turn in the hand).
struct InHand {
  Vec3 com = Vec3::Zero();        // in the hand frame
  Vec3 world_com = Vec3::Zero();  // in the world (the object's) frame
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
};
InHand in_hand(const mjData* d, int object, int hand, const Eigen::Matrix3d& rt) {
  const Vec3 com(d->xipos[3 * object], d->xipos[3 * object + 1], d->xipos[3 * object + 2]);
  const Vec3 hand_pos(d->xpos[3 * hand], d->xpos[3 * hand + 1], d->xpos[3 * hand + 2]);
  const mjtNum* q = d->xquat + 4 * object;
  return {rt * (com - hand_pos), com, Eigen::Quaterniond(q[0], q[1], q[2], q[3])};
}

// Contacts of the object at the end with the hand (`hand_contacts`) and with the table.
void end_contacts(const mjModel* m, const mjData* d, int object, LiftResult& r) {
  for (int c = 0; c < d->ncon; ++c) {
    const int b1 = m->geom_bodyid[d->contact[c].geom1], b2 = m->geom_bodyid[d->contact[c].geom2];
    if ((b1 == object) == (b2 == object)) continue;
    if (b1 == 0 || b2 == 0) ++r.table_contacts_at_end;
    else r.contacts_at_end += 1;
  }
}

// The verdict, from the object's centre of mass (session 9; until then from its frame's
// origin, which on a catalogue object lies at its base: a hammer pinched near its centre of
// mass that turned 13 deg in the pads moved its origin 5.7 cm, its centre of mass 1.6 cm).
// Held, the "still held" after the lift and the 2 s hold: the object was carried (its
// centre of mass rose at least lift - tolerance: a part sliding down in the hand fails here),
// it is at rest in the hand over the hold (its centre of mass moved less than the tolerance in
// the hand frame), and at the end it touches the hand and not the table (a long part pivoting
// in the hand until its end rests on the table is not held by the hand alone). A turn in the
// hand that comes to rest, as a bucket swinging under its bail, is reported (turned_deg,
// offset_change_m), not a failure. A hand that starts inside the object beyond
// start_overlap_limit_m gets no verdict: MuJoCo pushes the overlap out with forces the
// drives cannot give, and a real hand would have struck the object on its way.
void verdict(const LiftOptions& o, LiftResult& r) {
  r.held = r.object_rise_m > o.lift_m - o.held_tolerance_m && r.hold_drift_m < o.held_tolerance_m &&
           r.contacts_at_end > 0 && r.table_contacts_at_end == 0;
  std::ostringstream why;
  why.precision(3);
  if (r.contacts_dropped > 0) {
    // Not a verdict: the engine left contacts out (the buffer above should make this unreachable).
    why << "MuJoCo dropped contacts (" << r.contacts_dropped << " times): no verdict";
  } else if (r.start_penetration_m > o.start_overlap_limit_m) {
    why << "the hand starts " << r.start_penetration_m * 1000 << " mm inside the object: no verdict";
  } else if (r.held) {
    return;
  } else if (r.object_rise_m < o.held_tolerance_m) {
    why << "the object stayed down (rose " << r.object_rise_m * 100 << " cm)";
  } else if (r.object_rise_m <= o.lift_m - o.held_tolerance_m || r.contacts_at_end == 0) {
    why << "the object slipped " << r.offset_change_m * 100 << " cm in the hand (rose "
        << r.object_rise_m * 100 << " cm, turned " << r.turned_deg << " deg)";
  } else if (r.table_contacts_at_end > 0) {
    why << "the object still leans on the table (rose " << r.object_rise_m * 100 << " cm)";
  } else {
    why << "the object was still slipping in the hand during the hold (" << r.hold_drift_m * 100
        << " cm)";
  }
  r.held = false;
  r.problem = why.str();
}

double start_overlap(const mjModel* m, const mjData* d, int object) {
  double deepest = 0;  // the deepest hand-object overlap before anything moves
  for (int c = 0; c < d->ncon; ++c) {
    const int b1 = m->geom_bodyid[d->contact[c].geom1], b2 = m->geom_bodyid[d->contact[c].geom2];
    if ((b1 == object) != (b2 == object) && b1 != 0 && b2 != 0) deepest = std::max(deepest, -d->contact[c].dist);
  }
  return deepest;
}

LiftResult simulate(Run& run, const LiftOptions& o, const Eigen::Quaterniond& q,
                    const std::vector<double>& ctrl, const std::vector<Ramp>& ramps,
                    const std::vector<std::pair<int, int>>& ratchets = {}) {
  const mjModel* m = run.m;
  mjData* d = run.d;
  const Vec3 up = o.up.normalized();
  const int object = mj_name2id(m, mjOBJ_BODY, "object");
  const int hand = mj_name2id(m, mjOBJ_BODY, "hand");
  for (std::size_t i = 0; i < ctrl.size(); ++i) d->ctrl[3 + i] = ctrl[i];
  mj_forward(m, d);
  LiftResult r;
  r.start_penetration_m = start_overlap(m, d, object);
  const Eigen::Matrix3d rt = q.normalized().toRotationMatrix().transpose();
  const InHand start = in_hand(d, object, hand, rt);
  InHand closed, hold;  // at the end of the closing, at the start of the hold
  const int steps = static_cast<int>(std::ceil((o.close_s + o.lift_s + o.hold_s) / o.timestep_s));
  bool closed_taken = false, hold_taken = false;
  r.peak_contacts = d->ncon;
  for (int s = 0; s < steps; ++s) {
    const double t = d->time;
    const double f = std::clamp((t - o.close_s) / o.lift_s, 0.0, 1.0);
    const Vec3 lift_hand = rt * (o.lift_m * f * up);
    for (int k = 0; k < 3; ++k) d->ctrl[k] = lift_hand[k];  // the arm's slides, hand frame
    if (!closed_taken && t >= o.close_s) closed = in_hand(d, object, hand, rt), closed_taken = true;
    if (!hold_taken && t >= o.close_s + o.lift_s) hold = in_hand(d, object, hand, rt), hold_taken = true;
    for (const Ramp& ramp : ramps) d->ctrl[ramp.actuator] = ramp.at(t);
    for (const auto& [act, adr] : ratchets) d->ctrl[act] = std::max(d->ctrl[act], d->qpos[adr]);
    mj_step(m, d);
    r.peak_contacts = std::max(r.peak_contacts, d->ncon);
  }
  if (!closed_taken) closed = start;
  if (!hold_taken) hold = closed;
  r.contact_buffer = m->nconmax;
  r.contacts_dropped = d->warning[mjWARN_CONTACTFULL].number + d->warning[mjWARN_CNSTRFULL].number;
  r.simulated_s = d->time;
  const InHand end = in_hand(d, object, hand, rt);
  r.object_rise_m = (end.world_com - start.world_com).dot(up);
  r.offset_change_m = (end.com - closed.com).norm();
  r.hold_drift_m = (end.com - hold.com).norm();
  r.turned_deg = end.q.angularDistance(closed.q) * 180 / 3.14159265358979323846;
  end_contacts(m, d, object, r);
  verdict(o, r);
  return r;
}

}  // namespace

namespace {

// Session 10: the hand's contact shapes cut into short pieces (the same volume). MuJoCo 2.2 finds
// a mesh-box or mesh-capsule contact by MPR, whose normal follows the line between the two
// shapes' centres: a 20 mm pad pinching a part near its tip had its centre far above the part,
// and the contact normal tilted to vertical (traced, wrench_009 view 0: 26 N pressing the part
// down, the pads sliding over it when the hand rose). A short piece beside the part has its
// centre level with it, and its normal is the side's (Lift.GripperPinchesFlatPliersLyingOnTheTable:
// stayed down with one pad box, held with the stack).
constexpr int kLinkSegments = 3;  // capsules per BH8 link
constexpr int kPadSegments = 5;   // boxes per pad (BH8 and gripper)

// A link of `length_m` along x from the body's origin as kLinkSegments capsules end to end.
std::string capsule_segments(double length_m, double radius_m, const std::string& friction) {
  std::string x;
  for (int i = 0; i < kLinkSegments; ++i)
    x += "<geom type=\"capsule\" fromto=\"" + v3(Vec3(length_m * i / kLinkSegments, 0, 0)) + " " +
         v3(Vec3(length_m * (i + 1) / kLinkSegments, 0, 0)) + "\" size=\"" + std::to_string(radius_m) + "\" " +
         kHandGeom + friction + "/>\n";
  return x;
}

// The box at `centre_m` with half extents `half_m` as kPadSegments boxes along `axis` (0-2).
std::string box_segments(const Vec3& centre_m, const Vec3& half_m, int axis, const std::string& friction) {
  Vec3 half = half_m;
  half[axis] /= kPadSegments;
  std::string x;
  for (int i = 0; i < kPadSegments; ++i) {
    Vec3 c = centre_m;
    c[axis] += -half_m[axis] + (2 * i + 1) * half[axis];
    x += "<geom type=\"box\" pos=\"" + v3(c) + "\" size=\"" + v3(half) + "\" " + kHandGeom + friction + "/>\n";
  }
  return x;
}

}  // namespace

LiftResult lift_barrett(const geometry::TriangleMesh& object, const robot::BarrettHandModel& h,
                        const robot::HandPose& grasp, const LiftOptions& o) {
  if (object.empty()) throw InputError("object mesh", "no triangles");
  Scene s;
  object_xml(s, object, o, 1 + 3 * (1 + 2 * kLinkSegments + kPadSegments));  // palm, 3 x (knuckle, proximal, distal, pad)
  constexpr double kPi = 3.14159265358979323846;
  const int r_of[3] = {-1, 1, 0}, j_of[3] = {1, 1, -1};
  const double distal_max = h.distal_ratio * h.proximal_max_rad;
  s.xml << "<body name=\"hand\" pos=\"" << v3(grasp.wrist_position_m) << "\" quat=\""
        << quat(grasp.orientation) << "\">\n" << hand_slides();
  s.xml << "<geom type=\"cylinder\" size=\"" << h.palm_radius_m << " " << h.palm_surface_m / 2
        << "\" pos=\"0 0 " << h.palm_surface_m / 2 << "\" " << kHandGeom << "friction=\"" << o.friction
        << " 0.005 0.0001\"/>\n";
  for (int k = 0; k < 3; ++k) {
    const std::string f = "f" + std::to_string(k + 1);
    const double theta1 = r_of[k] * grasp.joints.spread_rad - j_of[k] * kPi / 2;
    const std::string fr = "friction=\"" + std::to_string(o.friction) + " 0.005 0.0001\" ";
    s.xml << "<body name=\"" << f << "_knuckle\" pos=\"" << r_of[k] * h.aw_m << " 0 " << h.dw_m
          << "\" quat=\"" << quat(about_z(theta1)) << "\">\n"
          << "<geom type=\"capsule\" fromto=\"0 0 0 " << h.a1_m << " 0 0\" size=\"" << h.link_radius_m
          << "\" " << kHandGeom << fr << "/>\n"
          << "<body name=\"" << f << "_proximal\" pos=\"" << h.a1_m << " 0 0\" quat=\""
          << quat(about_x(kPi / 2) * about_z(h.phi2_rad)) << "\">\n"
          << "<joint name=\"" << f << "p\" type=\"hinge\" axis=\"0 0 1\" limited=\"true\" range=\"0 "
          << h.proximal_max_rad << "\" damping=\"0.02\" armature=\"0.005\"/>\n"
          << capsule_segments(h.a2_m, h.link_radius_m, fr)
          << "<body name=\"" << f << "_distal\" pos=\"" << h.a2_m << " 0 0\" quat=\""
          << quat(about_z(h.phi3_rad)) << "\">\n"
          << "<joint name=\"" << f << "d\" type=\"hinge\" axis=\"0 0 1\" limited=\"true\" range=\"0 "
          << distal_max << "\" damping=\"0.02\" armature=\"0.005\"/>\n"
          << capsule_segments(h.a3_m, h.link_radius_m, fr)
          << box_segments(Vec3(h.a3_m - h.pad_length_m / 2, h.d3_m / 2, 0),
                          Vec3(h.pad_length_m / 2, h.d3_m / 2, h.pad_half_width_m), 0, fr)
          << "</body>\n</body>\n</body>\n";
  }
  s.xml << "</body>\n</worldbody>\n<equality>\n";
  for (int k = 1; k <= 3; ++k)
    s.xml << "<joint joint1=\"f" << k << "d\" joint2=\"f" << k << "p\" polycoef=\"0 " << h.distal_ratio
          << " 0 0 0\"/>\n";
  s.xml << "</equality>\n<actuator>\n" << hand_actuators();
  for (int k = 1; k <= 3; ++k)
    s.xml << "<position joint=\"f" << k << "p\" kp=\"20\" ctrllimited=\"true\" ctrlrange=\"0 "
          << h.proximal_max_rad << "\" forcelimited=\"true\" forcerange=\"" << -h.proximal_effort_nm << " "
          << h.proximal_effort_nm << "\"/>\n";
  // The BH8's worm drives are not backdrivable: a ratchet per finger resists opening only.
  for (int k = 1; k <= 3; ++k)
    s.xml << "<position joint=\"f" << k << "p\" kp=\"500\" forcelimited=\"true\" forcerange=\"0 "
          << 20 * h.proximal_effort_nm << "\"/>\n";
  s.xml << "</actuator>\n</mujoco>\n";
  return sized_run(s, [&](Run& run) {
    for (int k = 0; k < 3; ++k) {
      const double q0 = std::max(0.0, grasp.joints.proximal_rad[k] - o.open_rad);
      run.d->qpos[run.m->jnt_qposadr[mj_name2id(run.m, mjOBJ_JOINT, ("f" + std::to_string(k + 1) + "p").c_str())]] = q0;
      run.d->qpos[run.m->jnt_qposadr[mj_name2id(run.m, mjOBJ_JOINT, ("f" + std::to_string(k + 1) + "d").c_str())]] =
          h.distal_ratio * q0;
    }
    std::vector<std::pair<int, int>> ratchets;
    std::vector<double> ctrl = {h.proximal_max_rad, h.proximal_max_rad, h.proximal_max_rad};
    for (int k = 0; k < 3; ++k) {
      const int adr = run.m->jnt_qposadr[mj_name2id(run.m, mjOBJ_JOINT, ("f" + std::to_string(k + 1) + "p").c_str())];
      ratchets.push_back({6 + k, adr});
      ctrl.push_back(run.d->qpos[adr]);
    }
    // The BH8's fingers keep their servo targets at the closed limit from the start (no speed
    // limit: no cited BH8 finger speed; with an uncited 1.0 rad/s the session-8 study lost 3 of the
    // BH8's holds, docs/barrett-hand.md).
    return simulate(run, o, grasp.orientation, ctrl, {}, ratchets);
  });
}

// The gripper's finger servo gain, N per m of the target ahead of the finger: a choice, kept
// from session 5 (no figure for it in franka_description).
constexpr double kJawKp = 2000;

LiftResult lift_parallel_jaw(const geometry::TriangleMesh& object, const robot::ParallelJawModel& j,
                             const robot::JawPose& grasp, const LiftOptions& o) {
  if (object.empty()) throw InputError("object mesh", "no triangles");
  Scene s;
  object_xml(s, object, o, 1 + 2 * (1 + kPadSegments));  // body, 2 x (finger, pad segments)
  const std::string fr = "friction=\"" + std::to_string(o.friction) + " 0.005 0.0001\" ";
  const double finger_top = j.pad_centre_m - j.pad_half_m.z();
  const double finger_half_z = std::max(0.5 * (finger_top - j.finger_joint_m), 1e-4);
  s.xml << "<body name=\"hand\" pos=\"" << v3(grasp.wrist_position_m) << "\" quat=\""
        << quat(grasp.orientation) << "\">\n" << hand_slides()
        << "<geom type=\"box\" pos=\"0 0 " << j.body_half_m.z() << "\" size=\"" << v3(j.body_half_m)
        << "\" " << kHandGeom << fr << "/>\n";
  for (int side = 0; side < 2; ++side) {
    const std::string name = side == 0 ? "left" : "right";
    s.xml << "<body name=\"" << name << "\" pos=\"0 0 " << j.finger_joint_m << "\" quat=\""
          << quat(about_z(side == 0 ? 0.0 : 3.14159265358979323846)) << "\">\n"
          << "<joint name=\"" << name << "\" type=\"slide\" axis=\"0 1 0\" limited=\"true\" range=\"0 "
          << j.max_half_opening_m << "\" damping=\"5\" armature=\"0.1\"/>\n"
          << "<geom type=\"box\" pos=\"0 " << j.finger_half_m.y() << " " << finger_half_z << "\" size=\""
          << j.finger_half_m.x() << " " << j.finger_half_m.y() << " " << finger_half_z << "\" "
          << kHandGeom << fr << "/>\n"
          << box_segments(Vec3(0, j.pad_half_m.y(), j.pad_centre_m - j.finger_joint_m), j.pad_half_m, 2, fr)
          << "</body>\n";
  }
  s.xml << "</body>\n</worldbody>\n<equality>\n<joint joint1=\"right\" joint2=\"left\" polycoef=\"0 1 0 0 0\"/>\n"
        << "</equality>\n<actuator>\n" << hand_actuators();
  // One drive per finger joint, each clipped at that joint's effort (the hand file gives the
  // effort per joint, as franka_description does for both finger joints), so each pad presses
  // with the full effort. The closing target runs on past closed, to -effort / kp, so the servo
  // is saturated wherever the pads stop: they press with the effort whatever the object's
  // width (the gripper's grasp is force-controlled). Session 9: with one drive on the left
  // joint and its target at closed, a pad pressed min(kp x half-opening, effort) / 2: 2.5 N on a
  // 5 mm part, at most 10 N (measured on the hammer's handle), against 20 N.
  const double past_closed = -j.finger_effort_n / kJawKp;
  for (const char* joint : {"left", "right"})
    s.xml << "<position joint=\"" << joint << "\" kp=\"" << kJawKp << "\" ctrllimited=\"true\" ctrlrange=\""
          << past_closed << " " << j.max_half_opening_m << "\" forcelimited=\"true\" forcerange=\""
          << -j.finger_effort_n << " " << j.finger_effort_n << "\"/>\n";
  s.xml << "</actuator>\n</mujoco>\n";
  return sized_run(s, [&](Run& run) {
    const double q0 = std::clamp(grasp.half_opening_m, 0.0, j.max_half_opening_m);
    run.d->qpos[run.m->jnt_qposadr[mj_name2id(run.m, mjOBJ_JOINT, "left")]] = q0;
    run.d->qpos[run.m->jnt_qposadr[mj_name2id(run.m, mjOBJ_JOINT, "right")]] = q0;
    return simulate(run, o, grasp.orientation, {q0, q0},
                    {{3, q0, past_closed, j.finger_velocity_mps}, {4, q0, past_closed, j.finger_velocity_mps}});
  });
}

}  // namespace prehend::simulation
