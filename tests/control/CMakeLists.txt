hdrive_gtest(hdrive_control_tests
  SOURCES
    test_io_linearizing_law.cpp
    test_tilt_io_law.cpp
    test_outer_loop.cpp
    test_virtual_model.cpp
    test_high_level_controller.cpp
    test_io_linearizing_controller.cpp
    test_servo_design.cpp
    test_servo_filter.cpp
    test_servo_loop3.cpp
    test_third_order_profile.cpp
    test_circle_trajectory.cpp
    test_experiments.cpp
    test_cascade.cpp
    test_chained_form.cpp
    test_chained_form_controller.cpp
  LIBS hdrive_control
  LABELS control)
target_include_directories(hdrive_control_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
