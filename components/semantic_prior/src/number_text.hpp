#pragma once
// Numbers in the YAML files this library writes: the shortest of 15 or 17 significant digits
// that reads back as the same double (0.4, not 0.40000000000000002).

#include <iomanip>
#include <sstream>
#include <string>

namespace harc::semantic_prior::detail {

inline std::string number_text(double v) {
  std::ostringstream out;
  out << std::setprecision(15) << v;
  if (std::stod(out.str()) == v) return out.str();
  out.str("");
  out << std::setprecision(17) << v;
  return out.str();
}

}  // namespace harc::semantic_prior::detail
