// Reading and writing URDF. The reader walks the XML itself (with tinyxml, the XML library
// urdfdom uses) so that every error says the file, the line, the element and the attribute:
// urdfdom's parser only returns nullptr and prints its reason on stderr, and on some errors
// (a number it cannot read in <inertial>) it gives up on the element part-way and returns a
// model with zeros in it. So the walk checks every attribute urdfdom would read, with the
// grammar urdfdom uses, and takes the numbers itself; urdfdom then parses the same text as
// a last check that the file is a URDF it accepts (every other URDF tool reads it).
//
// Everything here is linear in the size of the text (the tree checks are in
// description_check.cc and are linear too).

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <unordered_map>
#include <vector>

#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>

#include "poincare/systems/multibody/internal/description_check.h"
#include "poincare/systems/multibody/internal/urdf_io_internal.h"
#include "poincare/systems/multibody/multibody_description.h"

namespace poincare {
namespace multibody_internal {
namespace {

// Deeper element nesting than this is refused before tinyxml parses the text: tinyxml
// parses (and frees) elements recursively and overflows the stack on some 10^5 levels. A
// URDF needs 5 (robot, link, visual, geometry, mesh); extensions such as <gazebo> a few more.
constexpr int kMaxElementDepth = 100;

[[noreturn]] void Throw(const SourceLocator& where, const std::string& what) {
  throw std::invalid_argument(where.function + ": " + what);
}

std::string Quoted(const std::string& s) { return "'" + s + "'"; }

std::string AtLine(const SourceLocator& where, const TiXmlElement& element) {
  return where.source + " line " + std::to_string(element.Row());
}

// A value as the messages show it: control bytes as '?', at most 40 characters.
std::string Shown(const std::string& value) {
  std::string out;
  for (const char c : value) {
    if (out.size() >= 40) return out + "...";
    out += (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) ? '?' : c;
  }
  return out;
}

int LineOf(const std::string& text, std::size_t offset) {
  int line = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) line += text[i] == '\n';
  return line;
}

// ---------------------------------------------------------------------------------------
// The text before tinyxml sees it.

// The deepest element nesting, without building a tree: skips comments, CDATA, processing
// instructions, declarations and quoted attribute values. Stops at the first place the
// text cannot be XML (tinyxml reports it then). Returns the offset where kMaxElementDepth
// is exceeded, or npos.
std::size_t FindExcessiveNesting(const std::string& xml) {
  int depth = 0;
  std::size_t i = 0;
  const std::size_t n = xml.size();
  const auto skip_past = [&](const char* end) {
    const std::size_t at = xml.find(end, i);
    i = at == std::string::npos ? n : at + std::strlen(end);
  };
  while (i < n) {
    const std::size_t open = xml.find('<', i);
    if (open == std::string::npos) return std::string::npos;
    i = open;
    if (xml.compare(i, 4, "<!--") == 0) {
      skip_past("-->");
    } else if (xml.compare(i, 9, "<![CDATA[") == 0) {
      skip_past("]]>");
    } else if (xml.compare(i, 2, "<?") == 0) {
      skip_past("?>");
    } else if (xml.compare(i, 2, "<!") == 0) {
      skip_past(">");
    } else if (xml.compare(i, 2, "</") == 0) {
      --depth;
      skip_past(">");
    } else {
      // A start tag: find its '>' outside quotes; "/>" closes it at once.
      ++i;
      char quote = 0;
      bool closed = false;
      while (i < n) {
        const char c = xml[i];
        if (quote != 0) {
          if (c == quote) quote = 0;
        } else if (c == '"' || c == '\'') {
          quote = c;
        } else if (c == '>') {
          closed = xml[i - 1] == '/';
          ++i;
          break;
        }
        ++i;
      }
      if (!closed && ++depth > kMaxElementDepth) return open;
    }
  }
  return std::string::npos;
}

// The XML text without a UTF-8 byte-order mark, or an error for what cannot be URDF.
std::string PrepareText(const std::string& xml, const SourceLocator& where) {
  std::string text = xml;
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);  // XML allows a UTF-8 BOM
  if (text.compare(0, 2, "\xFF\xFE") == 0 || text.compare(0, 2, "\xFE\xFF") == 0) {
    Throw(where, where.source + ": the text is UTF-16 (it starts with a UTF-16 byte-order "
                                "mark); expected UTF-8. Save the URDF as UTF-8.");
  }
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) {
    Throw(where, where.source + ": the text is empty; expected a URDF document "
                                "(<robot name=\"...\"> ... </robot>).");
  }
  if (text[first] != '<') {
    Throw(where, where.source + ": not XML: the text starts with '" +
                     Shown(text.substr(first, 20)) +
                     "' instead of an XML element ('<'); expected a URDF document "
                     "(<robot name=\"...\"> ... </robot>). Check that the file or string "
                     "is the URDF itself, not its path or another format.");
  }
  const std::size_t nul = text.find('\0');
  if (nul != std::string::npos) {
    Throw(where, where.source + " line " + std::to_string(LineOf(text, nul)) +
                     ": the text contains a NUL byte, which XML does not allow; expected "
                     "UTF-8 text. Check that the file is not binary or truncated.");
  }
  const std::size_t deep = FindExcessiveNesting(text);
  if (deep != std::string::npos) {
    Throw(where, where.source + " line " + std::to_string(LineOf(text, deep)) +
                     ": elements are nested more than " + std::to_string(kMaxElementDepth) +
                     " deep; a URDF needs about 5 levels (robot, link, visual, geometry, "
                     "mesh). Check for unclosed elements.");
  }
  return text;
}

// ---------------------------------------------------------------------------------------
// Numbers, read as urdfdom reads them.

// urdfdom reads a number as std::istringstream >> double in the classic locale and accepts
// it only if the whole text is consumed: leading white space, an optional sign, digits with
// an optional decimal point, an optional exponent; no trailing characters, no NaN or inf.
// This is that grammar, with the reason when the text is not a number.
enum class NumberStatus { kOk, kEmpty, kNotFinite, kOutOfRange, kNotANumber };

NumberStatus ParseNumber(const std::string& text, double* value) {
  std::size_t i = 0;
  const std::size_t n = text.size();
  while (i < n && std::strchr(" \t\n\v\f\r", text[i]) != nullptr && text[i] != '\0') ++i;
  if (i == n) return NumberStatus::kEmpty;
  const std::size_t start = i;
  const bool plus = text[i] == '+';
  if (text[i] == '+' || text[i] == '-') ++i;
  std::string rest = text.substr(i);
  for (char& c : rest) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (rest == "nan" || rest == "inf" || rest == "infinity" || rest.rfind("nan(", 0) == 0) {
    return NumberStatus::kNotFinite;
  }
  std::size_t digits = 0;
  while (i < n && std::isdigit(static_cast<unsigned char>(text[i]))) ++i, ++digits;
  if (i < n && text[i] == '.') {
    ++i;
    while (i < n && std::isdigit(static_cast<unsigned char>(text[i]))) ++i, ++digits;
  }
  if (digits == 0) return NumberStatus::kNotANumber;
  if (i < n && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    if (i < n && (text[i] == '+' || text[i] == '-')) ++i;
    std::size_t exponent_digits = 0;
    while (i < n && std::isdigit(static_cast<unsigned char>(text[i]))) ++i, ++exponent_digits;
    if (exponent_digits == 0) return NumberStatus::kNotANumber;
  }
  if (i != n) return NumberStatus::kNotANumber;
  const char* begin = text.data() + start + (plus ? 1 : 0);
  const auto result = std::from_chars(begin, text.data() + n, *value);
  if (result.ec == std::errc::result_out_of_range) return NumberStatus::kOutOfRange;
  if (result.ec != std::errc() || result.ptr != text.data() + n) return NumberStatus::kNotANumber;
  return std::isfinite(*value) ? NumberStatus::kOk : NumberStatus::kOutOfRange;
}

const char* Problem(NumberStatus status) {
  switch (status) {
    case NumberStatus::kOk:
      return "";
    case NumberStatus::kEmpty:
      return "is empty";
    case NumberStatus::kNotFinite:
      return "is not finite";
    case NumberStatus::kOutOfRange:
      return "is out of the range of a double";
    case NumberStatus::kNotANumber:
      return "is not a number";
  }
  return "";
}

// Reads the attributes of one element, with messages that name the element's owner (a
// link, a joint, a material), the line, the element and the attribute.
class ElementReader {
 public:
  ElementReader(const SourceLocator& where, const TiXmlElement& element, std::string owner)
      : where_(where), element_(element), owner_(std::move(owner)) {}

  const char* Get(const char* attribute) const { return element_.Attribute(attribute); }

  [[noreturn]] void Fail(const char* attribute, const std::string& what) const {
    const char* value = Get(attribute);
    std::string shown = "<" + std::string(element_.Value());
    if (value != nullptr) shown += " " + std::string(attribute) + "=\"" + Shown(value) + "\"";
    Throw(where_, AtLine(where_, element_) + ", " + owner_ + ", " + shown + ">: " + what);
  }

  [[noreturn]] void FailMissing(const char* attribute, const std::string& expected) const {
    Throw(where_, AtLine(where_, element_) + ", " + owner_ + ", <" + element_.Value() +
                      ">: no " + attribute + " attribute; expected " + expected + ".");
  }

  // A number; `expected` says what it is ("the mass in kg, such as 1.5").
  double Scalar(const char* attribute, const char* expected, bool required,
                double default_value = 0.0) const {
    const char* text = Get(attribute);
    if (text == nullptr) {
      if (required) FailMissing(attribute, expected);
      return default_value;
    }
    double value = 0.0;
    const NumberStatus status = ParseNumber(text, &value);
    if (status != NumberStatus::kOk) {
      Fail(attribute, "the value " + Quoted(Shown(text)) + " " + Problem(status) +
                          "; expected " + expected + ".");
    }
    return value;
  }

  // `count` numbers separated by spaces (urdfdom splits on ' ' only).
  std::vector<double> Numbers(const char* attribute, int count, const char* expected) const {
    const std::string text = Get(attribute);
    std::vector<std::string> pieces;
    std::size_t start = 0;
    while (start <= text.size()) {
      const std::size_t end = std::min(text.find(' ', start), text.size());
      if (end > start) pieces.push_back(text.substr(start, end - start));
      start = end + 1;
    }
    const std::string expectation = "; expected " + std::to_string(count) +
                                    " numbers separated by spaces: " + expected + ".";
    if (pieces.empty()) Fail(attribute, "the value is empty" + expectation);
    std::vector<double> values(pieces.size());
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      const NumberStatus status = ParseNumber(pieces[k], &values[k]);
      if (status != NumberStatus::kOk) {
        Fail(attribute, "component " + std::to_string(k + 1) + " " + Quoted(Shown(pieces[k])) +
                            " " + Problem(status) + expectation);
      }
    }
    if (static_cast<int>(pieces.size()) != count) {
      Fail(attribute, "it has " + std::to_string(pieces.size()) + " component" +
                          (pieces.size() == 1 ? "" : "s") + expectation);
    }
    return values;
  }

  Eigen::Vector3d Vector3(const char* attribute, const char* expected,
                          const Eigen::Vector3d& default_value) const {
    if (Get(attribute) == nullptr) return default_value;
    const std::vector<double> v = Numbers(attribute, 3, expected);
    return Eigen::Vector3d(v[0], v[1], v[2]);
  }

  // urdfdom's rgba: four numbers in [0, 1].
  void Color(const char* attribute) const {
    if (Get(attribute) == nullptr) return;
    const std::vector<double> rgba = Numbers(attribute, 4, "red, green, blue, alpha in [0, 1]");
    for (std::size_t k = 0; k < rgba.size(); ++k) {
      if (rgba[k] < 0.0 || rgba[k] > 1.0) {
        Fail(attribute, "component " + std::to_string(k + 1) + " is " + FormatDouble(rgba[k]) +
                            "; expected red, green, blue, alpha in [0, 1].");
      }
    }
  }

 private:
  const SourceLocator& where_;
  const TiXmlElement& element_;
  std::string owner_;
};

// The only child element of this name, or nullptr; two of them are an error (URDF readers
// use the first and ignore the rest, so the second is a mistake either way).
const TiXmlElement* SingleChild(const SourceLocator& where, const TiXmlElement& parent,
                                const char* tag, const std::string& owner) {
  const TiXmlElement* first = parent.FirstChildElement(tag);
  if (first == nullptr) return nullptr;
  const TiXmlElement* second = first->NextSiblingElement(tag);
  if (second != nullptr) {
    Throw(where, AtLine(where, *second) + ", " + owner + ": a second <" + tag + "> in <" +
                     parent.Value() + "> (the first is at line " +
                     std::to_string(first->Row()) +
                     "); URDF allows one and reads only the first. Remove one of them.");
  }
  return first;
}

struct Pose {
  Eigen::Vector3d xyz{Eigen::Vector3d::Zero()};
  Eigen::Vector3d rpy{Eigen::Vector3d::Zero()};
};

Pose ReadOrigin(const SourceLocator& where, const TiXmlElement& parent,
                const std::string& owner) {
  Pose pose;
  const TiXmlElement* origin = SingleChild(where, parent, "origin", owner);
  if (origin == nullptr) return pose;
  const ElementReader r(where, *origin, owner);
  pose.xyz = r.Vector3("xyz", "x y z in m, such as \"0 0 0.5\"", pose.xyz);
  pose.rpy = r.Vector3("rpy", "roll pitch yaw in rad, such as \"0 0 1.57\"", pose.rpy);
  return pose;
}

// <visual> and <collision>: poincare does not use them, but urdfdom reads them (and logs
// an error, without a line, for a geometry it cannot read).
void CheckGeometry(const SourceLocator& where, const TiXmlElement& holder,
                   const std::string& owner) {
  ReadOrigin(where, holder, owner);
  const TiXmlElement* geometry = SingleChild(where, holder, "geometry", owner);
  if (geometry == nullptr) {
    Throw(where, AtLine(where, holder) + ", " + owner + ": <" + holder.Value() +
                     "> has no <geometry>; URDF needs one (box, cylinder, sphere or mesh).");
  }
  const TiXmlElement* shape = geometry->FirstChildElement();  // urdfdom reads the first
  if (shape == nullptr) {
    Throw(where, AtLine(where, *geometry) + ", " + owner +
                     ": <geometry> has no shape; expected <box>, <cylinder>, <sphere> or "
                     "<mesh>.");
  }
  const ElementReader r(where, *shape, owner);
  const std::string type = shape->Value();
  if (type == "box") {
    if (r.Get("size") == nullptr) r.FailMissing("size", "the box's sizes x y z in m");
    r.Numbers("size", 3, "the box's sizes x y z in m, such as \"0.1 0.2 0.3\"");
  } else if (type == "cylinder") {
    r.Scalar("radius", "the radius in m, such as 0.05", true);
    r.Scalar("length", "the length in m, such as 0.3", true);
  } else if (type == "sphere") {
    r.Scalar("radius", "the radius in m, such as 0.05", true);
  } else if (type == "mesh") {
    if (r.Get("filename") == nullptr) r.FailMissing("filename", "the mesh file");
    if (r.Get("scale") != nullptr) r.Numbers("scale", 3, "scale factors x y z");
  } else {
    Throw(where, AtLine(where, *shape) + ", " + owner + ": unknown shape <" + Shown(type) +
                     "> in <geometry>; urdfdom reads <box>, <cylinder>, <sphere> and "
                     "<mesh>.");
  }
}

// Checks a <material>'s numbers; returns whether it defines a colour or a texture.
bool CheckMaterial(const SourceLocator& where, const TiXmlElement& material,
                   const std::string& owner) {
  const TiXmlElement* color = SingleChild(where, material, "color", owner);
  if (color != nullptr) ElementReader(where, *color, owner).Color("rgba");
  const TiXmlElement* texture = SingleChild(where, material, "texture", owner);
  return (color != nullptr && color->Attribute("rgba") != nullptr) ||
         (texture != nullptr && texture->Attribute("filename") != nullptr);
}

bool ParseJointType(const std::string& type, JointType* out) {
  if (type == "revolute") *out = JointType::kRevolute;
  else if (type == "continuous") *out = JointType::kContinuous;
  else if (type == "prismatic") *out = JointType::kPrismatic;
  else if (type == "fixed") *out = JointType::kFixed;
  else return false;
  return true;
}

// urdfdom's version check: "<major>.<minor>" with both integers, and only 1.0.
void CheckVersion(const SourceLocator& where, const TiXmlElement& robot) {
  const char* version = robot.Attribute("version");
  if (version == nullptr) return;
  const std::string v = version;
  const std::size_t dot = v.find('.');
  const auto is_integer = [](const std::string& s) {
    if (s.empty()) return false;
    for (const char c : s) {
      if (!std::isdigit(static_cast<unsigned char>(c))) return false;
    }
    return true;
  };
  const bool ok = dot != std::string::npos && v.find('.', dot + 1) == std::string::npos &&
                  is_integer(v.substr(0, dot)) && is_integer(v.substr(dot + 1)) &&
                  std::stoul(v.substr(0, dot).substr(0, 9)) == 1 &&
                  v.substr(dot + 1).find_first_not_of('0') == std::string::npos;
  if (!ok) {
    Throw(where, AtLine(where, robot) + ", <robot version=\"" + Shown(v) +
                     "\">: unsupported URDF version; expected version=\"1.0\" or no version "
                     "attribute.");
  }
}

// What the walk learns about the file: the description with its values, where each
// element is, and which links have <inertial>.
struct Prescan {
  MultibodyDescription description;
  SourceLocator where;
  std::unordered_map<std::string, bool> has_inertial;  // by link name
  std::set<std::string> materials;  // names of the materials defined so far
  bool declares_world{false};
};

// The name of a <link> or <joint> (`kind`), which must be present and unique among its
// kind; records its line in `lines`.
const char* ReadUniqueName(const SourceLocator& where, const TiXmlElement& e,
                           const std::string& kind, std::map<std::string, int>* lines) {
  const char* name = e.Attribute("name");
  if (name == nullptr || std::string(name).empty()) {
    Throw(where, AtLine(where, e) + ": a <" + kind + "> has no name attribute; every " + kind +
                     " needs a unique name=\"...\".");
  }
  const auto [previous, inserted] = lines->emplace(name, e.Row());
  if (!inserted) {
    Throw(where, AtLine(where, e) + ", " + kind + " " + Quoted(name) + ": two " + kind +
                     "s have the name " + Quoted(name) + " (the first at line " +
                     std::to_string(previous->second) + "); " + kind +
                     " names must be unique. Rename one of them.");
  }
  return name;
}

void ReadLink(const TiXmlElement& e, Prescan* scan) {
  SourceLocator& where = scan->where;
  const char* name = ReadUniqueName(where, e, "link", &where.link_lines);
  const std::string owner = "link " + Quoted(name);
  for (const char* tag : {"visual", "collision"}) {
    for (const TiXmlElement* v = e.FirstChildElement(tag); v != nullptr;
         v = v->NextSiblingElement(tag)) {
      CheckGeometry(where, *v, owner);
      const TiXmlElement* material = SingleChild(where, *v, "material", owner);
      if (material != nullptr) {
        const char* material_name = material->Attribute("name");
        if (material_name == nullptr) {
          ElementReader(where, *material, owner)
              .FailMissing("name", "a material name (urdfdom requires one)");
        }
        if (CheckMaterial(where, *material, owner)) {
          scan->materials.insert(material_name);
        } else if (scan->materials.count(material_name) == 0) {
          Throw(where, AtLine(where, *material) + ", " + owner + ": material " +
                           Quoted(material_name) +
                           " is not defined: no <material> of the robot (or of an earlier "
                           "link) has this name, and this one has no <color rgba=...> or "
                           "<texture filename=...>. Define it or add a colour.");
        }
      }
    }
  }
  const TiXmlElement* inertial = SingleChild(where, e, "inertial", owner);
  if (std::string(name) == kWorldLinkName) {
    if (inertial != nullptr) {
      Throw(where, AtLine(where, *inertial) + ", link 'world': the world frame has an "
                                              "<inertial>; the world is fixed and has no "
                                              "mass. Remove the <inertial>, or rename the "
                                              "link if it is a body of the robot.");
    }
    scan->declares_world = true;
    return;  // the world frame, not a link of the tree
  }
  LinkDescription link;
  link.name = name;
  scan->has_inertial[name] = inertial != nullptr;
  if (inertial != nullptr) {
    const Pose pose = ReadOrigin(where, *inertial, owner);
    const TiXmlElement* mass = SingleChild(where, *inertial, "mass", owner);
    if (mass == nullptr) {
      Throw(where, AtLine(where, *inertial) + ", " + owner +
                       ": <inertial> has no <mass value=\"...\"/>; add the link's mass in kg.");
    }
    link.mass_kg = ElementReader(where, *mass, owner)
                       .Scalar("value", "the link's mass in kg, such as 1.5", true);
    const TiXmlElement* inertia = SingleChild(where, *inertial, "inertia", owner);
    if (inertia == nullptr) {
      Throw(where, AtLine(where, *inertial) + ", " + owner +
                       ": <inertial> has no <inertia ixx=... ixy=... ixz=... iyy=... "
                       "iyz=... izz=.../>; add the inertia about the centre of mass in "
                       "kg m^2.");
    }
    const ElementReader r(where, *inertia, owner);
    double I[6];
    const char* const names[6] = {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"};
    for (int k = 0; k < 6; ++k) {
      if (r.Get(names[k]) == nullptr) {
        r.FailMissing(names[k], "all six of ixx ixy ixz iyy iyz izz in kg m^2 (URDF needs "
                                "them all)");
      }
      I[k] = r.Scalar(names[k], "an inertia entry in kg m^2, such as 0.01", true);
    }
    Eigen::Matrix3d I_in;  // about the centre of mass, in the inertial frame
    I_in << I[0], I[1], I[2], I[1], I[3], I[4], I[2], I[4], I[5];
    const Eigen::Matrix3d R_LI = RotationFromRpy(pose.rpy);
    link.p_LoLcm_L = pose.xyz;
    link.I_Lcm_L = R_LI * I_in * R_LI.transpose();
    // Keep it exactly symmetric (R I R^T is symmetric only up to rounding).
    link.I_Lcm_L = 0.5 * (link.I_Lcm_L + link.I_Lcm_L.transpose()).eval();
  }
  scan->description.links.push_back(std::move(link));
}

void ReadJoint(const TiXmlElement& e, Prescan* scan) {
  SourceLocator& where = scan->where;
  const char* name = ReadUniqueName(where, e, "joint", &where.joint_lines);
  const std::string owner = "joint " + Quoted(name);
  JointDescription joint;
  joint.name = name;
  const char* type = e.Attribute("type");
  if (type == nullptr) {
    Throw(where, AtLine(where, e) + ", " + owner +
                     ": no type attribute; expected type=\"revolute\", \"continuous\", "
                     "\"prismatic\" or \"fixed\".");
  }
  if (!ParseJointType(type, &joint.type)) {
    const std::string t = type;
    std::string hint;
    if (t == "floating") {
      hint = " For a free-flying robot, leave the root link without a joint to the world "
             "and set UrdfOptions::base = BaseJoint::kFloating.";
    } else if (t == "planar") {
      hint = " For a robot moving in the x-z plane, use revolute and prismatic joints "
             "and set UrdfOptions::planar = true (with BaseJoint::kFloating for a free "
             "planar base).";
    }
    Throw(where, AtLine(where, e) + ", " + owner + ": unsupported joint type " +
                     Quoted(Shown(t)) +
                     "; the supported types are 'revolute', 'continuous', 'prismatic' and "
                     "'fixed'." + hint);
  }
  const TiXmlElement* parent = SingleChild(where, e, "parent", owner);
  const TiXmlElement* child = SingleChild(where, e, "child", owner);
  if (parent == nullptr || parent->Attribute("link") == nullptr) {
    Throw(where, AtLine(where, e) + ", " + owner +
                     ": no <parent link=\"...\"/>; every joint names its parent link.");
  }
  if (child == nullptr || child->Attribute("link") == nullptr) {
    Throw(where, AtLine(where, e) + ", " + owner +
                     ": no <child link=\"...\"/>; every joint names its child link.");
  }
  joint.parent_link = parent->Attribute("link");
  joint.child_link = child->Attribute("link");
  const Pose origin = ReadOrigin(where, e, owner);
  joint.origin_xyz_m = origin.xyz;
  joint.origin_rpy_rad = origin.rpy;
  const TiXmlElement* axis = SingleChild(where, e, "axis", owner);
  if (axis != nullptr && joint.type != JointType::kFixed) {
    const ElementReader r(where, *axis, owner);
    if (r.Get("xyz") == nullptr) {
      r.FailMissing("xyz", "the axis direction in the joint frame, such as \"0 0 1\"");
    }
    joint.axis = r.Vector3("xyz", "the axis direction in the joint frame, such as \"0 0 1\"",
                           joint.axis);
  }
  const bool translational = joint.type == JointType::kPrismatic;
  const TiXmlElement* limit = SingleChild(where, e, "limit", owner);
  if (limit == nullptr &&
      (joint.type == JointType::kRevolute || joint.type == JointType::kPrismatic)) {
    Throw(where, AtLine(where, e) + ", " + owner + ": a " + type +
                     " joint needs <limit effort=\"...\" velocity=\"...\"/> in URDF "
                     "(poincare reads no limits and enforces none). Add it, or use type "
                     "\"continuous\" for an unlimited revolute joint.");
  }
  if (limit != nullptr) {
    const ElementReader r(where, *limit, owner);
    if (r.Get("effort") == nullptr || r.Get("velocity") == nullptr) {
      Throw(where, AtLine(where, *limit) + ", " + owner +
                       ": <limit> needs both effort=\"...\" and velocity=\"...\" in URDF "
                       "(poincare reads no limits and enforces none).");
    }
    r.Scalar("lower", translational ? "a position in m" : "an angle in rad", false);
    r.Scalar("upper", translational ? "a position in m" : "an angle in rad", false);
    r.Scalar("effort", translational ? "a force in N" : "a torque in N m", true);
    r.Scalar("velocity", translational ? "a speed in m/s" : "a rate in rad/s", true);
  }
  if (const TiXmlElement* s = SingleChild(where, e, "safety_controller", owner)) {
    const ElementReader r(where, *s, owner);
    r.Scalar("soft_lower_limit", "a number", false);
    r.Scalar("soft_upper_limit", "a number", false);
    r.Scalar("k_position", "a number", false);
    r.Scalar("k_velocity", "a number (URDF requires k_velocity)", true);
  }
  if (const TiXmlElement* c = SingleChild(where, e, "calibration", owner)) {
    const ElementReader r(where, *c, owner);
    r.Scalar("rising", "a number", false);
    r.Scalar("falling", "a number", false);
  }
  if (const TiXmlElement* m = SingleChild(where, e, "mimic", owner)) {
    const ElementReader r(where, *m, owner);
    if (r.Get("joint") == nullptr) r.FailMissing("joint", "the name of the joint to mimic");
    r.Scalar("multiplier", "a number", false);
    r.Scalar("offset", "a number", false);
  }
  if (const TiXmlElement* d = SingleChild(where, e, "dynamics", owner)) {
    const ElementReader r(where, *d, owner);
    if (r.Get("damping") == nullptr && r.Get("friction") == nullptr) {
      Throw(where, AtLine(where, *d) + ", " + owner +
                       ": <dynamics> has neither damping nor friction; URDF needs one of them "
                       "(poincare reads neither). Add one or remove the element.");
    }
    r.Scalar("damping", "a number", false);
    r.Scalar("friction", "a number", false);
  }
  scan->description.joints.push_back(std::move(joint));
}

Prescan PrescanUrdf(const std::string& text, const SourceLocator& where) {
  TiXmlDocument document;
  document.Parse(text.c_str(), nullptr, TIXML_ENCODING_UTF8);
  if (document.Error() && document.ErrorRow() <= 0) {
    Throw(where, where.source + ": not well-formed XML (" + document.ErrorDesc() +
                     "); expected a URDF document. Fix the XML syntax.");
  }
  if (document.Error()) {
    Throw(where, where.source + " line " + std::to_string(document.ErrorRow()) + " column " +
                     std::to_string(document.ErrorCol()) + ": not well-formed XML (" +
                     document.ErrorDesc() +
                     "); expected a URDF document. Fix the XML syntax at that place (this is "
                     "the first error the XML parser found).");
  }
  const TiXmlElement* robot = document.RootElement();
  if (robot == nullptr) {
    Throw(where, where.source + ": the document has no root element; expected <robot>.");
  }
  if (std::string(robot->Value()) != "robot") {
    Throw(where, AtLine(where, *robot) + ": the root element is <" + Shown(robot->Value()) +
                     ">; expected <robot name=\"...\"> as the root of a URDF.");
  }
  Prescan scan;
  scan.where = where;
  const char* robot_name = robot->Attribute("name");
  if (robot_name == nullptr) {
    Throw(where, AtLine(where, *robot) + ": <robot> has no name attribute; URDF requires "
                                         "<robot name=\"...\">.");
  }
  scan.description.name = robot_name;
  CheckVersion(where, *robot);
  // urdfdom reads the robot's materials before its links, wherever they are in the file.
  std::map<std::string, int> material_lines;
  for (const TiXmlElement* e = robot->FirstChildElement("material"); e != nullptr;
       e = e->NextSiblingElement("material")) {
    const char* name = e->Attribute("name");
    if (name == nullptr) {
      ElementReader(where, *e, "the robot").FailMissing("name", "a unique material name");
    }
    const auto [previous, inserted] = material_lines.emplace(name, e->Row());
    if (!inserted) {
      Throw(where, AtLine(where, *e) + ", material " + Quoted(name) +
                       ": two materials have this name (the first at line " +
                       std::to_string(previous->second) + "); URDF needs unique names.");
    }
    if (!CheckMaterial(where, *e, "material " + Quoted(name))) {
      Throw(where, AtLine(where, *e) + ", material " + Quoted(name) +
                       ": a material of the robot needs <color rgba=\"...\"/> or <texture "
                       "filename=\"...\"/>.");
    }
    scan.materials.insert(name);
  }
  for (const TiXmlElement* e = robot->FirstChildElement(); e != nullptr;
       e = e->NextSiblingElement()) {
    const std::string tag = e->Value();
    if (tag == "link") {
      ReadLink(*e, &scan);
    } else if (tag == "joint") {
      ReadJoint(*e, &scan);
    }
  }
  return scan;
}

}  // namespace

MultibodyDescription ReadUrdf(const std::string& xml, const UrdfOptions& options,
                              const std::string& function, const std::string& source,
                              SourceLocator* locator) {
  SourceLocator start;
  start.function = function;
  start.source = source;
  start.from_urdf = true;
  const std::string text = PrepareText(xml, start);
  Prescan scan = PrescanUrdf(text, start);
  const SourceLocator& where = scan.where;
  MultibodyDescription& description = scan.description;
  description.base = options.base;
  description.planar = options.planar;
  description.gravity_W = options.gravity_W;
  // A parent 'world' must be declared for urdfdom to accept the file.
  for (const JointDescription& joint : description.joints) {
    if (joint.parent_link == kWorldLinkName && !scan.declares_world) {
      Throw(where, where.WhereJoint(joint.name) +
                       ": the parent is 'world' but the URDF declares no <link name=\"world\"/>; "
                       "add that element (it stands for the world frame).");
    }
  }
  // The tree first: a misspelt parent is then an unknown link, named by its joint.
  CheckTopology(description, where);
  if (scan.declares_world) {
    bool used = false;
    for (const JointDescription& joint : description.joints) {
      used = used || joint.parent_link == kWorldLinkName;
    }
    if (!used) {
      Throw(where, where.WhereLink(kWorldLinkName) +
                       ": the URDF declares the world frame, but no joint has 'world' as its "
                       "parent, so the tree would have two roots. Attach the root link to "
                       "'world' with a joint, or remove <link name=\"world\"/> (the root is "
                       "then attached as UrdfOptions::base says).");
    }
  }
  // Links that move need an <inertial>.
  std::unordered_map<std::string, const JointDescription*> parent_joint_of;
  for (const JointDescription& joint : description.joints) {
    parent_joint_of[joint.child_link] = &joint;
  }
  for (const LinkDescription& link : description.links) {
    if (scan.has_inertial.at(link.name)) continue;
    const auto it = parent_joint_of.find(link.name);
    if (it == parent_joint_of.end()) {
      if (options.base == BaseJoint::kFloating) {
        Throw(where, where.WhereLink(link.name) +
                         ": the link has no <inertial>, but it is the floating base and needs a "
                         "mass and an inertia. Add <inertial> with <mass> and <inertia>.");
      }
      continue;
    }
    const JointDescription& joint = *it->second;
    if (joint.type != JointType::kFixed) {
      Throw(where, where.WhereLink(link.name) + ": the link has no <inertial>, but it is the " +
                       "child of " + JointTypeName(joint.type) + " joint " +
                       Quoted(joint.name) +
                       " and needs a mass and an inertia. Add <inertial> with <mass> and "
                       "<inertia>, or make the joint fixed if the link is a massless frame.");
    }
  }
  CheckDescription(description, where);
  // The walk above took the values; urdfdom must accept the same text.
  if (!urdf::parseURDF(text)) {
    Throw(where, where.source +
                     ": urdfdom could not parse the URDF although poincare's checks of the XML, "
                     "the numbers and the tree passed; urdfdom printed its reason on stderr. "
                     "Fix that element.");
  }
  if (locator != nullptr) *locator = where;
  return description;
}

std::string ReadFileOrThrow(const std::string& path, const std::string& function) {
  const std::string quoted = "'" + path + "'";
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    throw std::invalid_argument(function + ": cannot open the URDF file " + quoted +
                                ": it is a directory; expected a URDF file.");
  }
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) {
    const std::string reason = std::strerror(errno);
    throw std::invalid_argument(function + ": cannot open the URDF file " + quoted + ": " +
                                reason +
                                "; expected a readable file. Check the path (relative paths "
                                "are relative to the working directory) and its permissions.");
  }
  std::string text;
  char buffer[65536];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof(buffer), file)) > 0) text.append(buffer, n);
  const bool failed = std::ferror(file) != 0;
  const std::string reason = failed ? std::strerror(errno) : "";
  std::fclose(file);
  if (failed) {
    throw std::invalid_argument(function + ": cannot read the URDF file " + quoted + ": " +
                                reason + "; expected a readable file.");
  }
  return text;
}

}  // namespace multibody_internal

MultibodyDescription ReadUrdfFile(const std::string& path, const UrdfOptions& options) {
  const std::string function = "ReadUrdfFile()";
  return multibody_internal::ReadUrdf(multibody_internal::ReadFileOrThrow(path, function),
                                      options, function, "'" + path + "'");
}

MultibodyDescription ReadUrdfString(const std::string& xml, const UrdfOptions& options) {
  return multibody_internal::ReadUrdf(xml, options, "ReadUrdfString()", "<string>");
}

namespace {

// An attribute value as XML text: the five markup characters and the white space that an
// XML reader would normalize become references.
std::string Escaped(const std::string& value, const std::string& what) {
  std::string out;
  out.reserve(value.size());
  for (const char c : value) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      case '\t': out += "&#9;"; break;
      case '\n': out += "&#10;"; break;
      case '\r': out += "&#13;"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          throw std::invalid_argument(
              "WriteUrdfString(): " + what + " contains the control character " +
              std::to_string(static_cast<int>(static_cast<unsigned char>(c))) +
              ", which XML cannot hold; rename it.");
        }
        out += c;
    }
  }
  return out;
}

}  // namespace

std::string WriteUrdfString(const MultibodyDescription& description) {
  using multibody_internal::FormatDouble;
  const auto where = multibody_internal::MakeCodeLocator("WriteUrdfString()", description);
  multibody_internal::CheckDescription(description, where);
  for (const JointDescription& joint : description.joints) {
    if (joint.reflected_inertia != 0.0) {
      throw std::invalid_argument(
          "WriteUrdfString(): " + where.WhereJoint(joint.name) + ": reflected inertia " +
          FormatDouble(joint.reflected_inertia) +
          " cannot be written: URDF has no element for it. Build the model from the "
          "description instead, or set the reflected inertia after reading the URDF.");
    }
  }
  const auto v3 = [](const Eigen::Vector3d& v) {
    return FormatDouble(v.x()) + " " + FormatDouble(v.y()) + " " + FormatDouble(v.z());
  };
  const auto link_name = [](const std::string& name) {
    return Escaped(name, "link name '" + name + "'");
  };
  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n";
  out << "<robot name=\"" << Escaped(description.name, "the robot name") << "\">\n";
  bool uses_world = false;
  for (const JointDescription& joint : description.joints) {
    uses_world = uses_world || joint.parent_link == kWorldLinkName;
  }
  if (uses_world) out << "  <link name=\"world\"/>\n";
  for (const LinkDescription& link : description.links) {
    const bool massless = link.mass_kg == 0.0 && link.I_Lcm_L.isZero(0.0);
    if (massless) {
      out << "  <link name=\"" << link_name(link.name) << "\"/>\n";
      continue;
    }
    const Eigen::Matrix3d& I = link.I_Lcm_L;
    out << "  <link name=\"" << link_name(link.name) << "\">\n"
        << "    <inertial>\n"
        << "      <origin xyz=\"" << v3(link.p_LoLcm_L) << "\" rpy=\"0 0 0\"/>\n"
        << "      <mass value=\"" << FormatDouble(link.mass_kg) << "\"/>\n"
        << "      <inertia ixx=\"" << FormatDouble(I(0, 0)) << "\" ixy=\"" << FormatDouble(I(0, 1))
        << "\" ixz=\"" << FormatDouble(I(0, 2)) << "\" iyy=\"" << FormatDouble(I(1, 1))
        << "\" iyz=\"" << FormatDouble(I(1, 2)) << "\" izz=\"" << FormatDouble(I(2, 2))
        << "\"/>\n"
        << "    </inertial>\n"
        << "  </link>\n";
  }
  for (const JointDescription& joint : description.joints) {
    out << "  <joint name=\"" << Escaped(joint.name, "joint name '" + joint.name + "'")
        << "\" type=\"" << JointTypeName(joint.type) << "\">\n"
        << "    <parent link=\"" << link_name(joint.parent_link) << "\"/>\n"
        << "    <child link=\"" << link_name(joint.child_link) << "\"/>\n"
        << "    <origin xyz=\"" << v3(joint.origin_xyz_m) << "\" rpy=\"" << v3(joint.origin_rpy_rad)
        << "\"/>\n";
    if (joint.type != JointType::kFixed) {
      out << "    <axis xyz=\"" << v3(joint.axis) << "\"/>\n";
    }
    if (joint.type == JointType::kRevolute || joint.type == JointType::kPrismatic) {
      // URDF requires <limit> on these types; poincare does not read or enforce limits.
      out << "    <limit effort=\"0\" velocity=\"0\"/>\n";
    }
    out << "  </joint>\n";
  }
  out << "</robot>\n";
  return out.str();
}

}  // namespace poincare
