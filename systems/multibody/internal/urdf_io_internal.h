#pragma once

/// @file
/// Internal to poincare_multibody: the URDF reader behind ReadUrdfFile(),
/// ReadUrdfString() and MultibodyModel::FromUrdf*(), parameterized by the public function
/// name and source that its error messages should show.

#include <string>

#include "poincare/systems/multibody/internal/description_check.h"
#include "poincare/systems/multibody/multibody_description.h"

namespace poincare::multibody_internal {

/// Reads URDF text. `function` is the public function the user called; `source` is
/// "'<path>'" or "<string>". If `locator` is not null it receives the lines of the links
/// and joints, for messages about the model built from the description. Linear in the
/// length of the text.
MultibodyDescription ReadUrdf(const std::string& xml, const UrdfOptions& options,
                              const std::string& function, const std::string& source,
                              SourceLocator* locator = nullptr);

/// The whole file as a string. @throws std::invalid_argument if it is a directory or
/// cannot be opened or read (the message gives the system's reason).
std::string ReadFileOrThrow(const std::string& path, const std::string& function);

}  // namespace poincare::multibody_internal
