// The only file that sees liburdfdom: hand models from URDF files (include/prehend/robot/
// hand_model.h). The URDF gives the joint frames; we read the dimensions our closed-form
// kinematics use from them and check that the file has the layout those kinematics assume.
#include "prehend/robot/hand_model.h"

#include "prehend/error.h"
#include "prehend/resources/resources.h"
#include "prehend/utf8.h"

#include <Eigen/Geometry>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>


namespace prehend::robot {
namespace {

constexpr double kTol = 1e-6;  // metres / radians: layout checks

struct Reader {
  std::string file;
  urdf::ModelInterfaceSharedPtr model;

  [[noreturn]] void fail(const std::string& what) const { throw InputError(file, what); }

  urdf::JointConstSharedPtr joint(const std::string& name) const {
    urdf::JointConstSharedPtr j = model->getJoint(name);
    if (!j) fail("joint '" + name + "' missing (the " + model->getName() + " layout needs it)");
    return j;
  }
  urdf::LinkConstSharedPtr link(const std::string& name) const {
    urdf::LinkConstSharedPtr l = model->getLink(name);
    if (!l) fail("link '" + name + "' missing");
    return l;
  }
  Eigen::Vector3d xyz(const urdf::JointConstSharedPtr& j) const {
    const urdf::Vector3& p = j->parent_to_joint_origin_transform.position;
    return {p.x, p.y, p.z};
  }
  Eigen::Matrix3d rotation(const urdf::JointConstSharedPtr& j) const {
    const urdf::Rotation& r = j->parent_to_joint_origin_transform.rotation;
    return Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
  }
  Eigen::Vector3d axis(const urdf::JointConstSharedPtr& j) const {
    return {j->axis.x, j->axis.y, j->axis.z};
  }
  // A rotation about z only: its angle (else the file is not in the layout).
  double yaw_only(const urdf::JointConstSharedPtr& j) const {
    const Eigen::Matrix3d r = rotation(j);
    if ((r.col(2) - Eigen::Vector3d::UnitZ()).norm() > kTol)
      fail("joint '" + j->name + "': its origin must turn about z only");
    return std::atan2(r(1, 0), r(0, 0));
  }
  void expect(bool ok, const std::string& what) const {
    if (!ok) fail(what);
  }
  void expect_type(const urdf::JointConstSharedPtr& j, int type, const char* type_name) const {
    expect(j->type == type, "joint '" + j->name + "' must be " + type_name);
  }
  void expect_near(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const std::string& what) const {
    expect((a - b).norm() < kTol, what);
  }
  double upper(const urdf::JointConstSharedPtr& j) const {
    expect(j->limits != nullptr, "joint '" + j->name + "' has no <limit>");
    expect(std::abs(j->limits->lower) < kTol, "joint '" + j->name + "': lower limit must be 0");
    expect(j->limits->upper > 0 && std::isfinite(j->limits->upper),
           "joint '" + j->name + "': upper limit must be positive");
    return j->limits->upper;
  }
  double velocity(const urdf::JointConstSharedPtr& j) const {
    expect(j->limits && j->limits->velocity > 0 && std::isfinite(j->limits->velocity),
           "joint '" + j->name + "': velocity must be positive");
    return j->limits->velocity;
  }
  double effort(const urdf::JointConstSharedPtr& j) const {
    expect(j->limits && j->limits->effort > 0, "joint '" + j->name + "': effort must be positive");
    return j->limits->effort;
  }
  void expect_mimic(const urdf::JointConstSharedPtr& j, const std::string& of) const {
    expect(j->mimic != nullptr && j->mimic->joint_name == of,
           "joint '" + j->name + "' must mimic '" + of + "'");
    expect(std::abs(j->mimic->offset) < kTol, "joint '" + j->name + "': mimic offset must be 0");
  }
  // The first collision shape of a link, which must be of the given type.
  template <class Shape>
  std::shared_ptr<const Shape> shape(const std::string& link_name, int type, const char* type_name,
                                     Eigen::Vector3d* origin = nullptr) const {
    const urdf::LinkConstSharedPtr l = link(link_name);
    expect(l->collision && l->collision->geometry && l->collision->geometry->type == type,
           "link '" + link_name + "' needs a " + type_name + " collision shape");
    if (origin) {
      const urdf::Vector3& p = l->collision->origin.position;
      *origin = {p.x, p.y, p.z};
    }
    return std::static_pointer_cast<const Shape>(l->collision->geometry);
  }
};

BarrettHandModel read_barrett(const Reader& r) {
  BarrettHandModel h;
  constexpr double kHalfPi = 1.5707963267948966;
  // Spread joints: F1 at (-Aw, 0, Dw) turning about -z, F2 at (+Aw, 0, Dw) about +z (mimic of
  // F1), both with link 1 at -90 deg; F3 fixed at (0, 0, Dw) with link 1 at +90 deg.
  const auto s1 = r.joint("f1_spread"), s2 = r.joint("f2_spread"), b3 = r.joint("f3_base");
  r.expect_type(s1, urdf::Joint::REVOLUTE, "revolute");
  r.expect_type(s2, urdf::Joint::REVOLUTE, "revolute");
  r.expect_type(b3, urdf::Joint::FIXED, "fixed");
  r.expect_mimic(s2, "f1_spread");
  h.aw_m = r.xyz(s2).x();
  h.dw_m = r.xyz(s2).z();
  r.expect(h.aw_m > 0 && h.dw_m > 0, "joint 'f2_spread' must sit at x > 0, z > 0");
  r.expect_near(r.xyz(s1), {-h.aw_m, 0, h.dw_m}, "joint 'f1_spread' must mirror 'f2_spread' in x");
  r.expect_near(r.xyz(b3), {0, 0, h.dw_m}, "joint 'f3_base' must sit on the z axis at Dw");
  r.expect_near(r.axis(s1), {0, 0, -1}, "joint 'f1_spread' must turn about -z");
  r.expect_near(r.axis(s2), {0, 0, 1}, "joint 'f2_spread' must turn about +z");
  r.expect(std::abs(r.yaw_only(s1) + kHalfPi) < kTol && std::abs(r.yaw_only(s2) + kHalfPi) < kTol,
           "joints 'f1_spread', 'f2_spread' must start at -90 deg");
  r.expect(std::abs(r.yaw_only(b3) - kHalfPi) < kTol, "joint 'f3_base' must be at +90 deg");
  h.spread_max_rad = r.upper(s1);

  // Each finger: the knuckle offset A1 with the 90 deg twist, the proximal joint (offset Phi2),
  // the distal joint A2 further (offset Phi3, mimic ratio), the pad point (A3, D3).
  for (int k = 1; k <= 3; ++k) {
    std::string f = "f";  // (not "f" + to_string: GCC 12 warns a false -Wrestrict on it)
    f += std::to_string(k);
    const auto frame = r.joint(f + "_proximal_frame"), prox = r.joint(f + "_proximal"),
               dist = r.joint(f + "_distal"), tip = r.joint(f + "_tip");
    r.expect_type(frame, urdf::Joint::FIXED, "fixed");
    r.expect_type(prox, urdf::Joint::REVOLUTE, "revolute");
    r.expect_type(dist, urdf::Joint::REVOLUTE, "revolute");
    r.expect_type(tip, urdf::Joint::FIXED, "fixed");
    r.expect_mimic(dist, f + "_proximal");
    const Eigen::Matrix3d twist = r.rotation(frame);
    r.expect((twist - Eigen::AngleAxisd(kHalfPi, Eigen::Vector3d::UnitX()).toRotationMatrix()).norm() < kTol,
             "joint '" + frame->name + "' must twist by +90 deg about x");
    r.expect(r.xyz(prox).norm() < kTol && std::abs(r.xyz(frame).y()) < kTol &&
                 std::abs(r.xyz(frame).z()) < kTol,
             "joint '" + prox->name + "' must sit A1 along x of its knuckle");
    r.expect_near(r.axis(prox), {0, 0, 1}, "joint '" + prox->name + "' must turn about +z");
    r.expect_near(r.axis(dist), {0, 0, 1}, "joint '" + dist->name + "' must turn about +z");
    r.expect(std::abs(r.xyz(dist).y()) < kTol && std::abs(r.xyz(dist).z()) < kTol,
             "joint '" + dist->name + "' must sit A2 along x of the proximal link");
    r.expect(std::abs(r.xyz(tip).z()) < kTol, "joint '" + tip->name + "' must lie in the finger plane");
    const double a1 = r.xyz(frame).x(), a2 = r.xyz(dist).x(), a3 = r.xyz(tip).x(),
                 d3 = r.xyz(tip).y(), phi2 = r.yaw_only(prox), phi3 = r.yaw_only(dist),
                 ratio = dist->mimic->multiplier, qmax = r.upper(prox);
    if (k == 1) {
      h.a1_m = a1, h.a2_m = a2, h.a3_m = a3, h.d3_m = d3, h.phi2_rad = phi2, h.phi3_rad = phi3;
      h.distal_ratio = ratio, h.proximal_max_rad = qmax;
      h.proximal_effort_nm = r.effort(prox);
      r.expect(a1 > 0 && a2 > 0 && a3 > 0 && d3 >= 0, "finger 1's link lengths must be positive");
      r.expect(ratio > 0 && ratio < 2, "joint 'f1_distal': mimic multiplier must be in (0, 2)");
    } else {
      r.expect(std::abs(a1 - h.a1_m) < kTol && std::abs(a2 - h.a2_m) < kTol &&
                   std::abs(a3 - h.a3_m) < kTol && std::abs(d3 - h.d3_m) < kTol &&
                   std::abs(phi2 - h.phi2_rad) < kTol && std::abs(phi3 - h.phi3_rad) < kTol &&
                   std::abs(ratio - h.distal_ratio) < kTol && std::abs(qmax - h.proximal_max_rad) < kTol,
               "finger " + std::to_string(k) + " differs from finger 1 (the layout has three equal fingers)");
    }
  }
  Eigen::Vector3d palm_origin;
  const auto palm = r.shape<urdf::Cylinder>("palm", urdf::Geometry::CYLINDER, "cylinder", &palm_origin);
  r.expect(palm->radius > 0 && palm->length > h.dw_m - 0.02, "link 'palm': implausible cylinder");
  r.expect_near(palm_origin, {0, 0, palm->length / 2}, "link 'palm': the cylinder must start at the base");
  h.palm_radius_m = palm->radius;
  h.palm_surface_m = palm->length;
  const auto link = r.shape<urdf::Cylinder>("f1_proximal", urdf::Geometry::CYLINDER, "cylinder");
  r.expect(link->radius > 0 && link->radius < h.d3_m + 1e-12,
           "link 'f1_proximal': the link radius must be positive and at most D3");
  h.link_radius_m = link->radius;
  Eigen::Vector3d pad_origin;
  const auto pad = r.shape<urdf::Box>("f1_tip", urdf::Geometry::BOX, "box", &pad_origin);
  h.pad_length_m = pad->dim.x;
  h.pad_half_width_m = pad->dim.z / 2;
  r.expect(pad->dim.x > 0 && pad->dim.x <= h.a3_m + 1e-12 && std::abs(pad->dim.y - h.d3_m) < kTol,
           "link 'f1_tip': the pad box must be at most A3 long and D3 thick");
  r.expect_near(pad_origin, {-pad->dim.x / 2, -h.d3_m / 2, 0},
                "link 'f1_tip': the pad box must end at the tip and span the axis to D3");
  return h;
}

Eigen::Vector3d half_box(const Reader& r, const std::string& link, Eigen::Vector3d* origin) {
  const auto b = r.shape<urdf::Box>(link, urdf::Geometry::BOX, "box", origin);
  r.expect(b->dim.x > 0 && b->dim.y > 0 && b->dim.z > 0, "link '" + link + "': empty box");
  return {b->dim.x / 2, b->dim.y / 2, b->dim.z / 2};
}

ParallelJawModel read_jaw(const Reader& r) {
  ParallelJawModel j;
  const auto left = r.joint("left_finger"), right = r.joint("right_finger"),
             lpad = r.joint("left_pad"), rpad = r.joint("right_pad");
  r.expect_type(left, urdf::Joint::PRISMATIC, "prismatic");
  r.expect_type(right, urdf::Joint::PRISMATIC, "prismatic");
  r.expect_type(lpad, urdf::Joint::FIXED, "fixed");
  r.expect_type(rpad, urdf::Joint::FIXED, "fixed");
  r.expect_mimic(right, "left_finger");
  r.expect(std::abs(right->mimic->multiplier - 1) < kTol, "joint 'right_finger': mimic multiplier must be 1");
  j.finger_joint_m = r.xyz(left).z();
  r.expect(j.finger_joint_m > 0, "joint 'left_finger' must sit above the flange (z > 0)");
  r.expect_near(r.xyz(left), {0, 0, j.finger_joint_m}, "joint 'left_finger' must sit on the z axis");
  r.expect_near(r.xyz(right), r.xyz(left), "joints 'left_finger' and 'right_finger' must coincide");
  r.expect_near(r.axis(left), {0, 1, 0}, "joint 'left_finger' must slide along +y");
  r.expect_near(r.axis(right), {0, 1, 0}, "joint 'right_finger' must slide along +y of its frame");
  r.expect(std::abs(r.yaw_only(left)) < kTol, "joint 'left_finger' must not turn");
  r.expect(std::abs(std::abs(r.yaw_only(right)) - 3.141592653589793) < kTol,
           "joint 'right_finger' must be turned 180 deg about z");
  j.max_half_opening_m = r.upper(left);
  r.expect(std::abs(r.upper(right) - j.max_half_opening_m) < kTol, "the two fingers' travels differ");
  j.finger_effort_n = r.effort(left);
  j.finger_velocity_mps = r.velocity(left);
  const double pad = r.xyz(lpad).z();
  r.expect(pad > 0, "joint 'left_pad' must sit above the finger joint");
  r.expect_near(r.xyz(lpad), {0, 0, pad}, "joint 'left_pad' must sit on the finger's z axis");
  r.expect_near(r.xyz(rpad), r.xyz(lpad), "joints 'left_pad' and 'right_pad' must agree");
  j.pad_centre_m = j.finger_joint_m + pad;
  Eigen::Vector3d o;
  const Eigen::Vector3d body = half_box(r, "hand", &o);
  r.expect_near(o, {0, 0, body.z()}, "link 'hand': the box must start at the flange");
  j.body_half_m = body;
  j.finger_half_m = half_box(r, "left_finger", &o);
  r.expect_near(o, {0, j.finger_half_m.y(), j.finger_half_m.z()},
                "link 'left_finger': the box must lie outside the pad face, from the joint up");
  j.pad_half_m = half_box(r, "left_pad", &o);
  r.expect_near(o, {0, j.pad_half_m.y(), 0}, "link 'left_pad': the box must lie outside the pad face");
  return j;
}

}  // namespace

std::string hands_directory() { return resources::hands_dir(); }  // installed or source tree

HandModel load_hand(const std::string& name_or_file) {
  namespace fs = std::filesystem;
  std::string path = name_or_file;
  const bool looks_like_path = name_or_file.find('/') != std::string::npos ||
                               name_or_file.find('.') != std::string::npos;
  if (!looks_like_path) {
    path = hands_directory() + "/" + name_or_file + ".urdf";
    if (!fs::exists(path))
      throw InputError("hand", "unknown hand '" + name_or_file +
                                     "' (bundled: bh8-280, franka-hand; or give a URDF file)");
  }
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open the hand file");
  std::stringstream text;
  text << in.rdbuf();
  // TinyXML 2.6 (liburdfdom's parser) reads past the end of its buffer on malformed UTF-8 (a
  // multi-byte lead byte makes it skip bytes it never checks): the text is checked first.
  const std::string xml = text.str();
  if (const std::size_t bad = first_invalid_utf8(xml); bad != std::string::npos)
    throw InputError(path, "not a valid URDF (byte " + std::to_string(bad) + " is not UTF-8)");
  if (xml.find('\0') != std::string::npos) throw InputError(path, "not a valid URDF (a NUL byte)");
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);  // our own one-line errors
  Reader r{path, urdf::parseURDF(xml)};
  if (!r.model) throw InputError(path, "not a valid URDF (liburdfdom could not parse it)");
  HandModel h;
  h.name = r.model->getName();
  h.file = path;
  if (r.model->getJoint("f1_spread") || r.model->getJoint("f2_spread")) {
    h.kind = HandKind::kBarrett;
    h.barrett = read_barrett(r);
  } else if (r.model->getJoint("left_finger") || r.model->getJoint("right_finger")) {
    h.kind = HandKind::kParallelJaw;
    h.jaw = read_jaw(r);
  } else {
    throw InputError(path, "neither a three-finger BH8-layout hand (joint f1_spread) nor a "
                           "parallel-jaw gripper (joint left_finger)");
  }
  return h;
}

}  // namespace prehend::robot
