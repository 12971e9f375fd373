#include "holoplan/maps/footprint.hpp"

namespace holoplan::maps {

std::string Footprint::validate() const {
  if (!(std::isfinite(length) && length > 0.0)) return "footprint length " + std::to_string(length) + " must be > 0";
  if (!(std::isfinite(width) && width > 0.0)) return "footprint width " + std::to_string(width) + " must be > 0";
  if (!(std::isfinite(padding) && padding >= 0.0)) return "footprint padding " + std::to_string(padding) + " must be >= 0";
  return "";
}

}  // namespace holoplan::maps
