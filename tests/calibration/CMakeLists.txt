burrow_add_test(parameter_space_test SOURCES parameter_space_test.cpp LIBS burrow::calibration)
burrow_add_test(calibrate_test SOURCES calibrate_test.cpp LIBS burrow::calibration)
burrow_add_test(sizing_test SOURCES sizing_test.cpp LIBS burrow::calibration)
burrow_add_test(uncertainty_test SOURCES uncertainty_test.cpp LIBS burrow::calibration Eigen3::Eigen)
