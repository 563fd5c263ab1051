#include "solvers/search/face_assignment.h"

#include <cstddef>

namespace bladepath::search {

bool SameAssignment(const FaceAssignment& a, const FaceAssignment& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 1; i + 1 < a.size(); ++i) {
    if (a[i].face != b[i].face || a[i].held != b[i].held) return false;
  }
  return true;
}

}  // namespace bladepath::search
