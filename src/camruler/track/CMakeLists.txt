# track: multi-object trackers (ByteTrack, BoT-SORT with camera-motion compensation), the linear
# assignment solver, the Ultralytics tracker-file reader and the MOT metrics (docs/TRACKING.md).
camruler_module(track DEPS camruler::core camruler::synth camruler::detect opencv_video opencv_imgproc opencv_calib3d)
