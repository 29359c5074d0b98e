# Solids on a plane seen by a posed camera: the split of a silhouette into top face and sides,
# the height from their edges, and cuboid and cylinder fits to a silhouette. Shared by measure
# (a box or a can on the sheet) and plane (an object on the work plane).
camruler_module(solid DEPS camruler::core opencv_calib3d opencv_imgproc)
