#include "rosemotion/math.hpp"

namespace rosemotion {

Mat3 rot_x_deg(double deg) {
    double c = std::cos(deg * kDegToRad), s = std::sin(deg * kDegToRad);
    return Mat3{{{1, 0, 0}, {0, c, -s}, {0, s, c}}};
}
Mat3 rot_y_deg(double deg) {
    double c = std::cos(deg * kDegToRad), s = std::sin(deg * kDegToRad);
    return Mat3{{{c, 0, s}, {0, 1, 0}, {-s, 0, c}}};
}
Mat3 rot_z_deg(double deg) {
    double c = std::cos(deg * kDegToRad), s = std::sin(deg * kDegToRad);
    return Mat3{{{c, -s, 0}, {s, c, 0}, {0, 0, 1}}};
}
Mat3 rot_axis_deg(int axis, double deg) {
    return axis == 0 ? rot_x_deg(deg) : (axis == 1 ? rot_y_deg(deg) : rot_z_deg(deg));
}

Mat3 quat_to_basis(double x, double y, double z, double w) {
    Vec3 bx{1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)};
    Vec3 by{2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x)};
    Vec3 bz{2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)};
    return Mat3::from_columns(bx, by, bz);
}

}  // namespace rosemotion
