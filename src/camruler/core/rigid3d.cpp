#include "camruler/core/rigid3d.h"

namespace camruler {

Rigid3d Rigid3d::inverse() const {
  const cv::Matx33d rt = rotation.t();
  return {rt, -(rt * translation)};
}

Rigid3d operator*(const Rigid3d& c_from_b, const Rigid3d& b_from_a) {
  return {c_from_b.rotation * b_from_a.rotation,
          c_from_b.rotation * b_from_a.translation + c_from_b.translation};
}

}  // namespace camruler
