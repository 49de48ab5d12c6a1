# Walker arbitration (issue 13), first slice: the DDS-free core for maps (map_server format,
# OpenCV) and clothoids (G1 fitting, G2 splines; Eigen). The offline behavioural map, the
# online control law and the component come next (docs/walker_arbitration.md).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

harc_library(harc_walker_arbitration ALIAS harc::walker_arbitration
  SOURCES src/fresnel.cpp src/clothoid.cpp src/clothoid_spline.cpp src/occupancy_map.cpp
          src/map_image.cpp src/maneuver.cpp
  PRIVATE_DEPS Eigen3::Eigen ${OpenCV_LIBS})

harc_test(walker_clothoid_test
  SOURCES test/fresnel_test.cpp test/clothoid_test.cpp test/clothoid_spline_test.cpp
  DEPS harc::walker_arbitration)
harc_test(walker_map_test SOURCES test/occupancy_map_test.cpp
  DEPS harc::walker_arbitration ${OpenCV_LIBS})
