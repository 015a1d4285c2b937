#include "road/path_point.hpp"

#include <cmath>
#include <sstream>

#include "model/error.hpp"

namespace advroad {
namespace {

void require_positive(double value, const std::string& where, const char* what) {
  if (std::isfinite(value) && value > 0.0) return;
  std::ostringstream message;
  message << where << ": " << what << " must be positive and finite, got " << value;
  throw InputError(message.str());
}

}  // namespace

void validate_path_point(const PathPoint& point, const std::string& where) {
  if (!std::isfinite(point.x) || !std::isfinite(point.y)) {
    std::ostringstream message;
    message << where << ": coordinates must be finite, got (" << point.x << ", " << point.y << ")";
    throw InputError(message.str());
  }
  require_positive(point.speed_limit, where, "speed limit");
  require_positive(point.widths.left, where, "left half-width");
  require_positive(point.widths.right, where, "right half-width");
}

}  // namespace advroad
