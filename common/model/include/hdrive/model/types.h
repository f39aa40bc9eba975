// Fixed-size Eigen types shared by the models, control laws and analyses.
// Nothing called per sample may allocate, so every vector and matrix here has a compile-time size.
#pragma once

#include <Eigen/Core>

namespace hdrive {

using Vec2 = Eigen::Matrix<double, 2, 1>;
using Vec3 = Eigen::Matrix<double, 3, 1>;
using Vec4 = Eigen::Matrix<double, 4, 1>;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Vec8 = Eigen::Matrix<double, 8, 1>;
using Mat2 = Eigen::Matrix<double, 2, 2>;
using Mat3 = Eigen::Matrix<double, 3, 3>;
using Mat4 = Eigen::Matrix<double, 4, 4>;

/// Motor currents as the amplifiers see them [A]. i_y1 and i_y2 drive the two Y motors, i_x the
/// X motor on the beam. Positive current pushes the motor in its machine axis' positive direction.
struct MachineCurrents {
  double i_x = 0.0;
  double i_y1 = 0.0;
  double i_y2 = 0.0;
};

/// Torques on the link that the rigid-body models leave out (the digital twin's bearing friction
/// and gravity, common/twin), both positive in rigid3's theta direction (3.2) [N m].
///   relative: acts between link and X carriage (a bearing torque; its reaction turns the beam in tilt4)
///   absolute: acts on the link alone (gravity in a tilted plane; its pivot force is neglected)
struct LinkTorques {
  double relative = 0.0;
  double absolute = 0.0;
};

}  // namespace hdrive
