# track: multi-object trackers (ByteTrack, BoT-SORT with camera-motion compensation), the linear
# assignment solver, the Ultralytics tracker-file reader (YAML through yaml-cpp, Debian's
# libyaml-cpp-dev) and the MOT metrics (docs/TRACKING.md).
find_package(yaml-cpp REQUIRED)
camruler_module(track DEPS camruler::core camruler::detect opencv_video opencv_imgproc opencv_calib3d yaml-cpp)
