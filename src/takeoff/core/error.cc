#include "takeoff/core/error.h"

#include <sstream>

namespace takeoff {

std::string ViolatedConstraint(const std::string& name, double value,
                               const std::string& constraint) {
  std::ostringstream out;
  out << name << " = " << value << "; violated constraint " << constraint;
  return out.str();
}

void CheckOption(bool ok, const std::string& name, double value, const std::string& constraint) {
  if (!ok) throw InvalidOptions(ViolatedConstraint(name, value, constraint));
}

}  // namespace takeoff
