#include "vehsim/worlds/course_reference.hpp"

namespace vehsim {

std::optional<CourseReference> course_reference(const std::string& name) {
  // best car is group 7's; best drone is the best per terrain over all groups.
  if (name == "terrainA") return CourseReference{25.01, 36.56, 24.02, 24.42, 352.8, 342.4};
  if (name == "terrainB") return CourseReference{52.1, 66.36, 39.08, 44.26, 578.7, 522.5};
  if (name == "terrainC") return CourseReference{7.3, 10.0, 5.36, 5.52, 73.0, 69.3};
  if (name == "terrainD") return CourseReference{28.1, 30.35, 17.70, 18.22, 257.9, 249.2};
  if (name == "terrainE") return CourseReference{28.2, 37.43, 24.55, 25.14, 360.8, 310.4};
  return std::nullopt;
}

}  // namespace vehsim
