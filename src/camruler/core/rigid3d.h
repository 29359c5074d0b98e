// A rigid transform between two 3D frames, named after the frames it maps between (COLMAP's
// convention): `cam_from_world * point_in_world` is the point in the camera frame, so a chain
// reads right to left, `c_from_a = c_from_b * b_from_a`, and a wrong chain reads wrong.
//
//   camruler::Rigid3d cam_from_plane{rotation, translation};
//   cv::Vec3d point_in_cam = cam_from_plane * cv::Vec3d(10, 20, 0);
//   cv::Vec3d camera_centre_in_plane = cam_from_plane.inverse().translation;
//
// Units are the caller's (camruler uses millimetres). The rotation is assumed orthonormal
// (inverse() transposes it).
#pragma once

#include <opencv2/core.hpp>

namespace camruler {

struct Rigid3d {
  cv::Matx33d rotation = cv::Matx33d::eye();
  cv::Vec3d translation{0, 0, 0};  // the origin of the source frame, in the target frame

  cv::Vec3d operator*(const cv::Vec3d& point) const { return rotation * point + translation; }
  cv::Point3d operator*(const cv::Point3d& point) const {
    const cv::Vec3d p = *this * cv::Vec3d(point.x, point.y, point.z);
    return {p[0], p[1], p[2]};
  }
  // The transform the other way round: (b_from_a).inverse() is a_from_b.
  Rigid3d inverse() const;
  // The source frame's origin seen from the target frame is `translation`; this is the target
  // frame's origin in the source frame (for cam_from_world: the camera centre in the world).
  cv::Vec3d target_origin_in_source() const { return -(rotation.t() * translation); }
};

// c_from_a = c_from_b * b_from_a.
Rigid3d operator*(const Rigid3d& c_from_b, const Rigid3d& b_from_a);

}  // namespace camruler
