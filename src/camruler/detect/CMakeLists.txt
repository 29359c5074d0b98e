# detect: the Detector interface and the YOLO ONNX implementation. The ONNX protobuf classes
# (Debian's libonnx-dev) rewrite a model's graph in memory before OpenCV's DNN loads it; they stay
# out of the public headers (yolo_detector.h is a factory + pimpl).
find_package(Protobuf REQUIRED)
find_package(ONNX REQUIRED)
camruler_module(detect DEPS camruler::core opencv_dnn opencv_imgproc onnx_proto protobuf::libprotobuf)
# Tests and benchmarks link camruler_detect from other directories and build small ONNX graphs.
set_target_properties(onnx_proto protobuf::libprotobuf PROPERTIES IMPORTED_GLOBAL TRUE)
