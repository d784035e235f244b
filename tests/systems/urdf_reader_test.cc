// Tests of the URDF reader (ReadUrdfString/File, MultibodyModel::FromUrdf*) and writer
// (WriteUrdfString): every number is checked where it is written, with the line, the
// element and the attribute; inputs that would give a model with NaN dynamics are refused;
// and a fuzz-style test feeds the reader many malformed variants of a valid URDF.

#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "poincare/systems/multibody/multibody_model.h"

namespace poincare {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::ThrowsMessage;

auto Throws(const std::string& substring) {
  return ThrowsMessage<std::invalid_argument>(HasSubstr(substring));
}

// One link 'arm' on a joint 'pivot' to the world. Line numbers: <inertial> 5, <origin> 6,
// <mass> 7, <inertia> 8, <joint> 12, <origin> 15, <axis> 16, then `joint_extra`.
std::string ArmUrdf(const std::string& mass = "1", const std::string& ixx = "0.1",
                    const std::string& com_xyz = "0 0 -0.5", const std::string& joint_xyz = "0 0 0",
                    const std::string& joint_rpy = "0 0 0", const std::string& axis = "0 1 0",
                    const std::string& joint_type = "continuous",
                    const std::string& joint_extra = "", const std::string& izz = "0.1") {
  return "<?xml version=\"1.0\"?>\n"                                           // 1
         "<robot name=\"r\">\n"                                                // 2
         "  <link name=\"world\"/>\n"                                          // 3
         "  <link name=\"arm\">\n"                                             // 4
         "    <inertial>\n"                                                    // 5
         "      <origin xyz=\"" + com_xyz + "\" rpy=\"0 0 0\"/>\n"             // 6
         "      <mass value=\"" + mass + "\"/>\n"                              // 7
         "      <inertia ixx=\"" + ixx + "\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"" +
         izz + "\"/>\n"                                                        // 8
         "    </inertial>\n"                                                   // 9
         "  </link>\n"                                                         // 10
         "\n"                                                                  // 11
         "  <joint name=\"pivot\" type=\"" + joint_type + "\">\n"              // 12
         "    <parent link=\"world\"/>\n"                                      // 13
         "    <child link=\"arm\"/>\n"                                         // 14
         "    <origin xyz=\"" + joint_xyz + "\" rpy=\"" + joint_rpy + "\"/>\n"  // 15
         "    <axis xyz=\"" + axis + "\"/>\n" +                                // 16
         joint_extra +                                                         // 17
         "  </joint>\n"
         "</robot>\n";
}

std::string TempPath(const std::string& name) { return testing::TempDir() + name; }

// ---------------------------------------------------------------------------------------
// Numbers: NaN, inf, text, empty, wrong count; each named by line, element and attribute.

TEST(UrdfReaderTest, NanInertiaIsRejectedWithLineElementAndAttribute) {
  // urdfdom gives up on the <inertial> part-way and returns the link with zero inertia.
  EXPECT_THAT([] { MultibodyModel::FromUrdfString(ArmUrdf("1", "nan")); },
              Throws("MultibodyModel::FromUrdfString(): <string> line 8, link 'arm', <inertia "
                     "ixx=\"nan\">: the value 'nan' is not finite; expected an inertia entry "
                     "in kg m^2"));
}

TEST(UrdfReaderTest, MassThatIsNanInfOrTextIsReportedAsSuchNotAsZero) {
  EXPECT_THAT([] { ReadUrdfString(ArmUrdf("nan")); },
              Throws("<string> line 7, link 'arm', <mass value=\"nan\">: the value 'nan' is not "
                     "finite; expected the link's mass in kg"));
  EXPECT_THAT([] { ReadUrdfString(ArmUrdf("inf")); },
              Throws("<mass value=\"inf\">: the value 'inf' is not finite"));
  EXPECT_THAT([] { ReadUrdfString(ArmUrdf("-Infinity")); },
              Throws("<mass value=\"-Infinity\">: the value '-Infinity' is not finite"));
  EXPECT_THAT([] { ReadUrdfString(ArmUrdf("heavy")); },
              Throws("<string> line 7, link 'arm', <mass value=\"heavy\">: the value 'heavy' is "
                     "not a number"));
  EXPECT_THAT([] { ReadUrdfString(ArmUrdf("1e999")); },
              Throws("<mass value=\"1e999\">: the value '1e999' is out of the range of a double"));
  EXPECT_THAT([] { ReadUrdfString(ArmUrdf("")); },
              Throws("<string> line 7, link 'arm', <mass value=\"\">: the value '' is empty"));
  EXPECT_THAT([] { ReadUrdfString(ArmUrdf("heavy")); }, Not(Throws("mass is 0 kg")));
}

TEST(UrdfReaderTest, OriginWithNanTextOrWrongCountIsRejectedWithLocation) {
  EXPECT_THAT([] { ReadUrdfString(ArmUrdf("1", "0.1", "1 2")); },
              Throws("<string> line 6, link 'arm', <origin xyz=\"1 2\">: it has 2 components; "
                     "expected 3 numbers separated by spaces: x y z in m"));
  EXPECT_THAT([] { ReadUrdfString(ArmUrdf("1", "0.1", "0 0 0 0")); },
              Throws("<origin xyz=\"0 0 0 0\">: it has 4 components"));
  EXPECT_THAT([] { ReadUrdfString(ArmUrdf("1", "0.1", "0 0 0", "0 nan 0")); },
              Throws("<string> line 15, joint 'pivot', <origin xyz=\"0 nan 0\">: component 2 "
                     "'nan' is not finite"));
  EXPECT_THAT([] { ReadUrdfString(ArmUrdf("1", "0.1", "0 0 0", "0 0 0", "0 inf 0")); },
              Throws("<string> line 15, joint 'pivot', <origin rpy=\"0 inf 0\">: component 2 "
                     "'inf' is not finite; expected 3 numbers separated by spaces: roll pitch "
                     "yaw in rad"));
  EXPECT_THAT([] { ReadUrdfString(ArmUrdf("1", "0.1", "0 0 0", "0 0 0", "0 x 0")); },
              Throws("<origin rpy=\"0 x 0\">: component 2 'x' is not a number"));
  EXPECT_THAT([] { ReadUrdfString(ArmUrdf("1", "0.1", "0 0 0", "0 0 0", "")); },
              Throws("<origin rpy=\"\">: the value is empty"));
}

TEST(UrdfReaderTest, AxisWithNanOrWrongCountIsRejectedWithLocation) {
  EXPECT_THAT([] { ReadUrdfString(ArmUrdf("1", "0.1", "0 0 0", "0 0 0", "0 0 0", "0 nan 1")); },
              Throws("<string> line 16, joint 'pivot', <axis xyz=\"0 nan 1\">: component 2 "
                     "'nan' is not finite"));
  EXPECT_THAT([] { ReadUrdfString(ArmUrdf("1", "0.1", "0 0 0", "0 0 0", "0 0 0", "1")); },
              Throws("<string> line 16, joint 'pivot', <axis xyz=\"1\">: it has 1 component;"));
}

TEST(UrdfReaderTest, LimitDynamicsAndSafetyNumbersAreValidated) {
  const auto with = [](const std::string& extra, const std::string& type = "revolute") {
    return ArmUrdf("1", "0.1", "0 0 0", "0 0 0", "0 0 0", "0 1 0", type, extra);
  };
  EXPECT_THAT([&] { ReadUrdfString(with("    <limit effort=\"1\" velocity=\"fast\"/>\n")); },
              Throws("<string> line 17, joint 'pivot', <limit velocity=\"fast\">: the value "
                     "'fast' is not a number; expected a rate in rad/s"));
  EXPECT_THAT(
      [&] { ReadUrdfString(with("    <limit effort=\"1\" velocity=\"1\" lower=\"nan\"/>\n")); },
      Throws("line 17, joint 'pivot', <limit lower=\"nan\">: the value 'nan' is not finite"));
  // A continuous joint's <limit> is read by urdfdom too.
  EXPECT_THAT([&] { ReadUrdfString(with("    <limit effort=\"x\" velocity=\"1\"/>\n",
                                        "continuous")); },
              Throws("<limit effort=\"x\">: the value 'x' is not a number"));
  EXPECT_THAT([&] {
    ReadUrdfString(with("    <dynamics damping=\"0.1\" friction=\"inf\"/>\n", "continuous"));
  }, Throws("line 17, joint 'pivot', <dynamics friction=\"inf\">: the value 'inf' is not finite"));
  EXPECT_THAT([&] { ReadUrdfString(with("    <dynamics/>\n", "continuous")); },
              Throws("<dynamics> has neither damping nor friction"));
  EXPECT_THAT([&] {
    ReadUrdfString(with("    <safety_controller k_position=\"1\"/>\n", "continuous"));
  }, Throws("<safety_controller>: no k_velocity attribute"));
}

TEST(UrdfReaderTest, VisualNumbersAreValidatedThoughUnused) {
  std::string xml = ArmUrdf();
  xml.insert(xml.find("    <inertial>"),
             "    <visual>\n      <geometry><box size=\"1 1\"/></geometry>\n"
             "      <material name=\"red\"><color rgba=\"1 0 0 2\"/></material>\n"
             "    </visual>\n");
  EXPECT_THAT([&] { ReadUrdfString(xml); },
              Throws("<string> line 6, link 'arm', <box size=\"1 1\">: it has 2 components"));
  xml.replace(xml.find("size=\"1 1\""), 10, "size=\"1 1 1\"");
  EXPECT_THAT([&] { ReadUrdfString(xml); },
              Throws("<string> line 7, link 'arm', <color rgba=\"1 0 0 2\">: component 4 is 2; "
                     "expected red, green, blue, alpha in [0, 1]"));
}

TEST(UrdfReaderTest, NumbersInUrdfdomGrammarAreAccepted) {
  // Signs, exponents, a leading point and leading spaces: what urdfdom reads.
  const MultibodyDescription d = ReadUrdfString(
      ArmUrdf("+1.5e0", " .25", "0 0 -5E-1", "1.  0  2", "0 0 0", "0 -1 0", "continuous", "",
              "0.25"));
  EXPECT_EQ(d.links[0].mass_kg, 1.5);
  EXPECT_EQ(d.links[0].I_Lcm_L(0, 0), 0.25);
  EXPECT_EQ(d.links[0].p_LoLcm_L, Eigen::Vector3d(0.0, 0.0, -0.5));
  EXPECT_EQ(d.joints[0].origin_xyz_m, Eigen::Vector3d(1.0, 0.0, 2.0));
  EXPECT_EQ(d.joints[0].axis, Eigen::Vector3d(0.0, -1.0, 0.0));
}

TEST(UrdfReaderTest, TrailingCharactersAfterANumberAreRejected) {
  // urdfdom's std::istringstream reading requires the whole text to be the number.
  EXPECT_THAT([] { ReadUrdfString(ArmUrdf("1kg")); }, Throws("the value '1kg' is not a number"));
  EXPECT_THAT([] { ReadUrdfString(ArmUrdf("1 ")); }, Throws("the value '1 ' is not a number"));
  EXPECT_THAT([] { ReadUrdfString(ArmUrdf("0x10")); }, Throws("the value '0x10' is not a number"));
}

TEST(UrdfReaderTest, SecondOriginInAnElementIsRejected) {
  const std::string xml =
      ArmUrdf("1", "0.1", "0 0 0", "0 0 0", "0 0 0", "0 1 0", "continuous",
              "    <origin xyz=\"1 0 0\"/>\n");
  EXPECT_THAT([&] { ReadUrdfString(xml); },
              Throws("<string> line 17, joint 'pivot': a second <origin> in <joint> (the first "
                     "is at line 15); URDF allows one and reads only the first"));
}

// ---------------------------------------------------------------------------------------
// Models whose dynamics would be NaN.

TEST(UrdfReaderTest, PointMassOnItsOwnJointAxisIsRejectedAsSingularMassMatrix) {
  // A point mass (zero inertia) at the joint origin, on the axis: M = m r^2 + I_yy = 0.
  const std::string xml = ArmUrdf("1", "0", "0 0 0", "0 0 0", "0 0 0", "0 1 0", "continuous",
                                  "", "0");
  std::string point = xml;
  point.replace(point.find("iyy=\"0.1\""), 9, "iyy=\"0\"");
  EXPECT_THAT([&] { MultibodyModel::FromUrdfString(point); },
              Throws("MultibodyModel::FromUrdfString(): <string> line 12, joint 'pivot': the "
                     "mass matrix is singular at the default configuration (every joint "
                     "coordinate 0): this coordinate moves no inertia (its articulated inertia "
                     "is 0 kg m^2"));
  EXPECT_THAT([&] { MultibodyModel::FromUrdfString(point); },
              Throws("Link 'arm', with the links beyond it, has no inertia in this direction"));
}

TEST(UrdfReaderTest, PointMassOffItsAxisLoadsWithMassMatrixMRSquared) {
  std::string xml = ArmUrdf("2", "0", "0 0 -0.5", "0 0 0", "0 0 0", "0 1 0", "continuous", "",
                            "0");
  xml.replace(xml.find("iyy=\"0.1\""), 9, "iyy=\"0\"");
  const MultibodyModel model = MultibodyModel::FromUrdfString(xml);
  const auto ws = model.MakeWorkspace();
  Eigen::MatrixXd M;
  model.CalcMassMatrix(ws.get(), Eigen::VectorXd::Zero(1), &M);
  EXPECT_NEAR(M(0, 0), 2.0 * 0.25, 1e-15);  // m r^2 = 2 kg (0.5 m)^2
}

TEST(UrdfReaderTest, PointMassOnAnAxisThroughAChildIsRejectedNamingTheInnerJoint) {
  // Two point masses on the z axis, both joints about z: neither can be turned.
  MultibodyDescription d;
  d.name = "stack";
  LinkDescription a;
  a.name = "a";
  a.mass_kg = 1.0;
  LinkDescription b = a;
  b.name = "b";
  d.links = {a, b};
  JointDescription ja;
  ja.name = "ja";
  ja.parent_link = kWorldLinkName;
  ja.child_link = "a";
  ja.type = JointType::kContinuous;
  ja.axis = Eigen::Vector3d::UnitZ();
  JointDescription jb = ja;
  jb.name = "jb";
  jb.parent_link = "a";
  jb.child_link = "b";
  jb.origin_xyz_m = Eigen::Vector3d(0.0, 0.0, 1.0);
  d.joints = {ja, jb};
  EXPECT_THAT([&] { MultibodyModel model(d); },
              Throws("MultibodyModel::MultibodyModel(): description 'stack', joint 'jb': the "
                     "mass matrix is singular"));
}

TEST(UrdfReaderTest, FloatingPointMassBaseIsRejectedNamingItsRotation) {
  MultibodyDescription d;
  d.name = "ball";
  LinkDescription ball;
  ball.name = "ball";
  ball.mass_kg = 1.0;
  d.links = {ball};
  d.base = BaseJoint::kFloating;
  EXPECT_THAT([&] { MultibodyModel model(d); },
              Throws("link 'ball' (the floating base), velocity 'base_w"));
}

TEST(UrdfReaderTest, LongChainHasPositiveDefiniteMassMatrix) {
  // The check is relative to the largest articulated inertia, not to the composite inertia
  // of the whole chain (which grows as n^3): 3000 hanging links load.
  MultibodyDescription d;
  d.name = "chain";
  for (int i = 0; i < 3000; ++i) {
    LinkDescription l;
    l.name = "l" + std::to_string(i);
    l.mass_kg = 1.0;
    l.p_LoLcm_L = Eigen::Vector3d(0.0, 0.0, -0.5);
    l.I_Lcm_L = 0.1 * Eigen::Matrix3d::Identity();
    d.links.push_back(l);
    JointDescription j;
    j.name = "j" + std::to_string(i);
    j.type = JointType::kContinuous;
    j.parent_link = i == 0 ? std::string(kWorldLinkName) : "l" + std::to_string(i - 1);
    j.child_link = l.name;
    j.origin_xyz_m = Eigen::Vector3d(0.0, 0.0, i == 0 ? 0.0 : -1.0);
    j.axis = Eigen::Vector3d::UnitY();
    d.joints.push_back(j);
  }
  const MultibodyModel model(d);
  EXPECT_EQ(model.num_velocities(), 3000);
}

// ---------------------------------------------------------------------------------------
// The text and the file.

TEST(UrdfReaderTest, Utf8ByteOrderMarkIsAccepted) {
  const MultibodyDescription d = ReadUrdfString("\xEF\xBB\xBF" + ArmUrdf());
  EXPECT_EQ(d.links.size(), 1u);
  EXPECT_EQ(d.links[0].mass_kg, 1.0);
}

TEST(UrdfReaderTest, Utf16TextIsRejectedAsUtf16) {
  EXPECT_THAT([] { ReadUrdfString(std::string("\xFF\xFE<\0r\0", 6)); },
              Throws("<string>: the text is UTF-16"));
}

TEST(UrdfReaderTest, NulByteIsRejectedWithItsLine) {
  std::string xml = ArmUrdf();
  xml.insert(xml.find("  <joint"), std::string("\0", 1));
  EXPECT_THAT([&] { ReadUrdfString(xml); }, Throws("<string> line 12: the text contains a NUL"));
}

TEST(UrdfReaderTest, DeepNestingIsRejectedBeforeTheXmlParserOverflowsItsStack) {
  // tinyxml parses elements recursively: 10^5 levels overflow the stack.
  std::string xml = "<robot name=\"r\">\n";
  for (int i = 0; i < 100000; ++i) xml += "<a>";
  for (int i = 0; i < 100000; ++i) xml += "</a>";
  xml += "\n</robot>\n";
  EXPECT_THAT([&] { ReadUrdfString(xml); },
              Throws("<string> line 2: elements are nested more than 100 deep"));
}

TEST(UrdfReaderTest, DirectoryIsReportedAsADirectory) {
  const std::string dir = TempPath("urdf_reader_test_dir");
  std::filesystem::create_directories(dir);
  EXPECT_THAT([&] { MultibodyModel::FromUrdfFile(dir); },
              Throws("MultibodyModel::FromUrdfFile(): cannot open the URDF file '" + dir +
                     "': it is a directory; expected a URDF file."));
  EXPECT_THAT([&] { ReadUrdfFile(dir); }, Not(Throws("empty")));
}

TEST(UrdfReaderTest, UnreadableFileSaysPermissionDenied) {
  if (geteuid() == 0) GTEST_SKIP() << "root reads any file";
  const std::string path = TempPath("urdf_reader_test_unreadable.urdf");
  std::ofstream(path) << ArmUrdf();
  ASSERT_EQ(chmod(path.c_str(), 0), 0);
  EXPECT_THAT([&] { ReadUrdfFile(path); },
              Throws("ReadUrdfFile(): cannot open the URDF file '" + path +
                     "': Permission denied"));
}

TEST(UrdfReaderTest, PathThroughAFileSaysNotADirectory) {
  // The system's reason, whoever runs the test (root reads unreadable files).
  const std::string file = TempPath("urdf_reader_test_plain.urdf");
  std::ofstream(file) << ArmUrdf();
  EXPECT_THAT([&] { ReadUrdfFile(file + "/robot.urdf"); },
              Throws("ReadUrdfFile(): cannot open the URDF file '" + file +
                     "/robot.urdf': Not a directory"));
}

TEST(UrdfReaderTest, MissingFileSaysNoSuchFile) {
  EXPECT_THAT([] { ReadUrdfFile("/nonexistent/robot.urdf"); },
              Throws("cannot open the URDF file '/nonexistent/robot.urdf': No such file or "
                     "directory"));
}

// ---------------------------------------------------------------------------------------
// The tree.

TEST(UrdfReaderTest, MisspeltParentWithWorldDeclaredIsAnUnknownLinkNamedByTheJoint) {
  std::string xml = ArmUrdf();
  xml.replace(xml.find("<parent link=\"world\"/>"), 22, "<parent link=\"wrold\"/>");
  EXPECT_THAT([&] { ReadUrdfString(xml); },
              Throws("<string> line 12, joint 'pivot': unknown parent link 'wrold'; expected "
                     "one of 'arm' or 'world'."));
  EXPECT_THAT([&] { ReadUrdfString(xml); }, Not(Throws("two roots")));
}

TEST(UrdfReaderTest, RobotWithoutNameIsRejectedWithLine) {
  std::string xml = ArmUrdf();
  xml.replace(xml.find("<robot name=\"r\">"), 16, "<robot>");
  EXPECT_THAT([&] { ReadUrdfString(xml); },
              Throws("<string> line 2: <robot> has no name attribute"));
}

TEST(UrdfReaderTest, JointOriginPitchNearAQuarterTurnIsReadExactly) {
  // urdfdom stores rpy as a quaternion; its conversion back snaps a pitch within 4.5e-3 rad
  // of pi/2 to pi/2 and loses roll. The reader keeps the rpy written in the file.
  const MultibodyDescription d =
      ReadUrdfString(ArmUrdf("1", "0.1", "0 0 -0.5", "0 0 0", "0.3 1.569 0.2"));
  EXPECT_EQ(d.joints[0].origin_rpy_rad, Eigen::Vector3d(0.3, 1.569, 0.2));
}

// ---------------------------------------------------------------------------------------
// Writing.

TEST(UrdfReaderTest, WrittenNamesWithMarkupCharactersReadBackExactly) {
  MultibodyDescription d;
  d.name = "r&d <\"robot\"> 'one'";
  LinkDescription a;
  a.name = "link <a> & \"b\" 'c'";
  a.mass_kg = 1.0;
  a.p_LoLcm_L = Eigen::Vector3d(0.0, 0.0, -0.5);
  a.I_Lcm_L = 0.1 * Eigen::Matrix3d::Identity();
  LinkDescription b = a;
  b.name = "tab\there\nnewline&amp;";
  d.links = {a, b};
  JointDescription j1;
  j1.name = "j1 <&>\"'";
  j1.type = JointType::kContinuous;
  j1.parent_link = kWorldLinkName;
  j1.child_link = a.name;
  j1.axis = Eigen::Vector3d::UnitY();
  JointDescription j2 = j1;
  j2.name = "j2 &lt;";
  j2.parent_link = a.name;
  j2.child_link = b.name;
  j2.origin_xyz_m = Eigen::Vector3d(0.0, 0.0, -1.0);
  d.joints = {j1, j2};
  const std::string urdf = WriteUrdfString(d);
  const MultibodyDescription back = ReadUrdfString(urdf);
  EXPECT_EQ(back.name, d.name);
  ASSERT_EQ(back.links.size(), 2u);
  EXPECT_EQ(back.links[0].name, a.name);
  EXPECT_EQ(back.links[1].name, b.name);
  ASSERT_EQ(back.joints.size(), 2u);
  EXPECT_EQ(back.joints[0].name, j1.name);
  EXPECT_EQ(back.joints[1].name, j2.name);
  EXPECT_EQ(back.joints[1].parent_link, a.name);
  EXPECT_EQ(back.joints[1].child_link, b.name);
  EXPECT_EQ(WriteUrdfString(back), urdf);
}

TEST(UrdfReaderTest, WriteUrdfStringRefusesControlCharactersInNames) {
  MultibodyDescription d;
  d.name = "r";
  LinkDescription a;
  a.name = std::string("bell\a");
  d.links = {a};
  EXPECT_THAT([&] { WriteUrdfString(d); },
              Throws("WriteUrdfString(): link name 'bell\a' contains the control character 7"));
}

// ---------------------------------------------------------------------------------------
// Fuzz: mutations of a valid URDF. None may crash; each loads a model with finite dynamics
// or throws std::invalid_argument whose message says where (the source and a line, or a
// reason about the whole text).

const char* const kFuzzBase = R"(<?xml version="1.0"?>
<robot name="fuzz" version="1.0">
  <material name="grey">
    <color rgba="0.5 0.5 0.5 1"/>
  </material>
  <link name="world"/>
  <link name="base">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.1 0.1 0.1"/>
      </geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <geometry>
        <cylinder radius="0.05" length="0.2"/>
      </geometry>
    </collision>
  </link>
  <link name="upper">
    <inertial>
      <origin xyz="0 0 -0.25" rpy="0.1 0.2 0.3"/>
      <mass value="1"/>
      <inertia ixx="0.01" ixy="0.001" ixz="0" iyy="0.01" iyz="0" izz="0.005"/>
    </inertial>
    <visual>
      <geometry>
        <sphere radius="0.05"/>
      </geometry>
    </visual>
  </link>
  <link name="lower">
    <inertial>
      <mass value="0.5"/>
      <inertia ixx="0.005" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.002"/>
    </inertial>
  </link>
  <link name="tool"/>
  <joint name="slide" type="prismatic">
    <parent link="world"/>
    <child link="base"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="100" velocity="2"/>
  </joint>
  <joint name="shoulder" type="revolute">
    <parent link="base"/>
    <child link="upper"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="5"/>
    <dynamics damping="0.1" friction="0"/>
    <safety_controller soft_lower_limit="-2.9" soft_upper_limit="2.9" k_position="10" k_velocity="1"/>
    <calibration rising="0.1"/>
  </joint>
  <joint name="elbow" type="continuous">
    <parent link="upper"/>
    <child link="lower"/>
    <origin xyz="0 0 -0.5" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="wrist" type="fixed">
    <parent link="lower"/>
    <child link="tool"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
  </joint>
</robot>
)";

class Mutator {
 public:
  explicit Mutator(unsigned seed) : random_(seed) {}

  std::string Mutate(const std::string& base) {
    std::string text = base;
    const int count = 1 + Uniform(2);  // one to three mutations
    for (int m = 0; m < count; ++m) text = MutateOnce(text);
    return text;
  }

 private:
  int Uniform(int n) { return std::uniform_int_distribution<int>(0, n)(random_); }

  std::vector<std::string> Lines(const std::string& text) {
    std::vector<std::string> lines;
    std::size_t start = 0;
    while (start < text.size()) {
      const std::size_t end = text.find('\n', start);
      const std::size_t stop = end == std::string::npos ? text.size() : end + 1;
      lines.push_back(text.substr(start, stop - start));
      start = stop;
    }
    return lines;
  }

  static std::string Join(const std::vector<std::string>& lines) {
    std::string out;
    for (const std::string& l : lines) out += l;
    return out;
  }

  std::string RandomValue() {
    static const std::vector<std::string> values = {
        "nan", "NaN", "inf", "-inf", "Infinity", "heavy", "", " ", "1 2", "1 2 3 4", "0 0",
        "1e999", "-1e999", "1e-999", "0x10", "1,5", "1.5.5", "--1", "+", ".", "e5", "1e",
        "0", "-1", "-0.1", "1e300", "1e-300", "0 0 0", "0 0 1", "1 0 0", "0 nan 0",
        "0\t0\t1", "world", "base", "upper", "lower", "tool", "revolute", "fixed",
        "floating", "planar", "&amp;", "\xC3\xA9", "1.0", "2.0", "1 1 1 1", "0.5 0.5 0.5 2"};
    if (Uniform(4) == 0) {
      std::string bytes;
      const int n = Uniform(12);
      for (int i = 0; i < n; ++i) bytes += static_cast<char>(32 + Uniform(94));
      return bytes;
    }
    return values[Uniform(static_cast<int>(values.size()) - 1)];
  }

  std::string MutateOnce(const std::string& text) {
    std::vector<std::string> lines = Lines(text);
    if (lines.empty()) return text;
    const int line = Uniform(static_cast<int>(lines.size()) - 1);
    switch (Uniform(9)) {
      case 0:  // delete a line (an element, or half of one)
        lines.erase(lines.begin() + line);
        return Join(lines);
      case 1:  // duplicate a line
        lines.insert(lines.begin() + line, lines[line]);
        return Join(lines);
      case 2: {  // move a line elsewhere
        const std::string moved = lines[line];
        lines.erase(lines.begin() + line);
        lines.insert(lines.begin() + Uniform(static_cast<int>(lines.size())), moved);
        return Join(lines);
      }
      case 3:  // truncate the text
        return text.substr(0, static_cast<std::size_t>(Uniform(static_cast<int>(text.size()))));
      case 4:
      case 5:
      case 6: {  // replace an attribute value
        std::vector<std::size_t> values;
        for (std::size_t at = text.find("=\""); at != std::string::npos;
             at = text.find("=\"", at + 1)) {
          values.push_back(at + 2);
        }
        if (values.empty()) return text;
        const std::size_t start = values[Uniform(static_cast<int>(values.size()) - 1)];
        const std::size_t end = text.find('"', start);
        if (end == std::string::npos) return text;
        std::string value = RandomValue();
        for (char& c : value) c = c == '"' ? '\'' : c;
        return text.substr(0, start) + value + text.substr(end);
      }
      case 7: {  // random bytes somewhere
        std::string out = text;
        const int n = 1 + Uniform(8);
        for (int i = 0; i < n; ++i) {
          const std::size_t at = static_cast<std::size_t>(Uniform(static_cast<int>(out.size())));
          out.insert(at, 1, static_cast<char>(Uniform(255)));
        }
        return out;
      }
      case 8: {  // deep nesting at a line
        const int depth = Uniform(3) == 0 ? 50 + Uniform(200) : 1 + Uniform(20000);
        std::string open, close;
        for (int i = 0; i < depth; ++i) {
          open += "<n>";
          close += "</n>";
        }
        lines.insert(lines.begin() + line, open + close + "\n");
        return Join(lines);
      }
      default: {  // replace an element name
        const std::size_t at = text.find('<', static_cast<std::size_t>(Uniform(static_cast<int>(text.size()))));
        if (at == std::string::npos || at + 1 >= text.size()) return text;
        static const std::vector<std::string> tags = {"link", "joint", "origin", "axis",
                                                      "inertial", "mass", "inertia", "robot",
                                                      "limit", "x"};
        const std::size_t end = text.find_first_of(" />", at + 1);
        if (end == std::string::npos) return text;
        return text.substr(0, at + 1) + tags[Uniform(static_cast<int>(tags.size()) - 1)] +
               text.substr(end);
      }
    }
  }

  std::mt19937 random_;
};

// A message that says where: the source and a line, or a reason about the whole text.
bool IsLocated(const std::string& message) {
  if (message.find("<string> line ") != std::string::npos) return true;
  for (const char* whole : {"<string>: the text is empty", "<string>: not XML",
                            "<string>: the text is UTF-16", "<string>: not well-formed XML",
                            "<string>: the document has no root element",
                            "<string>: the robot has no links"}) {
    if (message.find(whole) != std::string::npos) return true;
  }
  return false;
}

TEST(UrdfReaderFuzzTest, MutatedUrdfEitherLoadsOrThrowsAnErrorWithItsLocation) {
  // The base loads (otherwise every mutation would fail for the same reason).
  ASSERT_NO_THROW(MultibodyModel::FromUrdfString(kFuzzBase));
  Mutator mutator(20261220);
  int loaded = 0;
  int rejected = 0;
  constexpr int kCases = 3000;
  for (int k = 0; k < kCases; ++k) {
    const std::string text = mutator.Mutate(kFuzzBase);
    try {
      const MultibodyModel model = MultibodyModel::FromUrdfString(text);
      const auto ws = model.MakeWorkspace();
      const Eigen::VectorXd q = Eigen::VectorXd::Zero(model.num_positions());
      const Eigen::VectorXd v = Eigen::VectorXd::Zero(model.num_velocities());
      Eigen::VectorXd vdot;
      model.CalcForwardDynamics(ws.get(), q, v, v, &vdot);
      ASSERT_TRUE(vdot.allFinite()) << "case " << k << " loads with non-finite dynamics:\n"
                                    << text;
      ++loaded;
    } catch (const std::invalid_argument& e) {
      const std::string message = e.what();
      ASSERT_TRUE(IsLocated(message)) << "case " << k << ": " << message << "\n" << text;
      ASSERT_THAT(message, Not(HasSubstr("urdfdom could not parse"))) << "case " << k << "\n"
                                                                      << text;
      ++rejected;
    } catch (const std::exception& e) {
      FAIL() << "case " << k << " throws an exception other than std::invalid_argument: "
             << e.what() << "\n" << text;
    }
  }
  // Both outcomes occur: the mutations are neither all harmless nor all fatal.
  EXPECT_GT(loaded, kCases / 50);
  EXPECT_GT(rejected, kCases / 2);
}

}  // namespace
}  // namespace poincare
