// Small fixed-size linear algebra for the engine (double precision).
//
// Conventions: column vectors; Mat3 is stored row-major, m[row][col].
// A *basis* is a Mat3 whose COLUMNS are the x, y, z axes of a frame expressed
// in world (Leap) coordinates (docs/skeleton.md 4.1).
#pragma once

#include <array>
#include <cmath>

namespace rosemotion {

struct Vec3 {
    double x = 0, y = 0, z = 0;

    constexpr double& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
    constexpr double operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
    friend constexpr Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
    friend constexpr Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
    friend constexpr Vec3 operator-(Vec3 a) { return {-a.x, -a.y, -a.z}; }
    friend constexpr Vec3 operator*(Vec3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
    friend constexpr Vec3 operator*(double s, Vec3 a) { return {a.x * s, a.y * s, a.z * s}; }
    friend constexpr Vec3 operator/(Vec3 a, double s) { return {a.x / s, a.y / s, a.z / s}; }
    Vec3& operator+=(Vec3 b) {
        x += b.x;
        y += b.y;
        z += b.z;
        return *this;
    }
    Vec3& operator-=(Vec3 b) {
        x -= b.x;
        y -= b.y;
        z -= b.z;
        return *this;
    }
    friend constexpr bool operator==(const Vec3&, const Vec3&) = default;
};

constexpr double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
constexpr Vec3 cross(Vec3 a, Vec3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
inline double norm(Vec3 a) { return std::sqrt(dot(a, a)); }
inline Vec3 normalized(Vec3 a) {
    double n = norm(a);
    return n > 0 ? a / n : Vec3{};
}

struct Mat3 {
    double m[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};

    static constexpr Mat3 identity() { return Mat3{}; }
    static constexpr Mat3 zero() { return Mat3{{{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}}; }
    /// Matrix whose columns are x, y, z.
    static constexpr Mat3 from_columns(Vec3 x, Vec3 y, Vec3 z) {
        return Mat3{{{x.x, y.x, z.x}, {x.y, y.y, z.y}, {x.z, y.z, z.z}}};
    }
    static constexpr Mat3 from_rows(Vec3 a, Vec3 b, Vec3 c) {
        return Mat3{{{a.x, a.y, a.z}, {b.x, b.y, b.z}, {c.x, c.y, c.z}}};
    }
    constexpr Vec3 col(int c) const { return {m[0][c], m[1][c], m[2][c]}; }
    constexpr Vec3 row(int r) const { return {m[r][0], m[r][1], m[r][2]}; }
    constexpr double* operator[](int r) { return m[r]; }
    constexpr const double* operator[](int r) const { return m[r]; }
    friend constexpr bool operator==(const Mat3&, const Mat3&) = default;
};

constexpr Mat3 transpose(const Mat3& a) {
    Mat3 r;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) r.m[i][j] = a.m[j][i];
    return r;
}
constexpr Mat3 operator*(const Mat3& a, const Mat3& b) {
    Mat3 r = Mat3::zero();
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) r.m[i][j] = a.m[i][0] * b.m[0][j] + a.m[i][1] * b.m[1][j] + a.m[i][2] * b.m[2][j];
    return r;
}
constexpr Vec3 operator*(const Mat3& a, Vec3 v) {
    return {a.m[0][0] * v.x + a.m[0][1] * v.y + a.m[0][2] * v.z, a.m[1][0] * v.x + a.m[1][1] * v.y + a.m[1][2] * v.z,
            a.m[2][0] * v.x + a.m[2][1] * v.y + a.m[2][2] * v.z};
}
constexpr double determinant(const Mat3& a) {
    return a.m[0][0] * (a.m[1][1] * a.m[2][2] - a.m[1][2] * a.m[2][1]) -
           a.m[0][1] * (a.m[1][0] * a.m[2][2] - a.m[1][2] * a.m[2][0]) +
           a.m[0][2] * (a.m[1][0] * a.m[2][1] - a.m[1][1] * a.m[2][0]);
}

/// Elementary rotations (angles in degrees), column-vector convention.
Mat3 rot_x_deg(double deg);
Mat3 rot_y_deg(double deg);
Mat3 rot_z_deg(double deg);
/// Rotation about one axis (0 = X, 1 = Y, 2 = Z), degrees; a BVH joint's
/// local rotation is the product of these in channel order.
Mat3 rot_axis_deg(int axis, double deg);

/// Quaternion (Hamilton, w last as in LeapC) to a basis (columns = axes).
Mat3 quat_to_basis(double x, double y, double z, double w);
/// A stored quaternion (any length; zero = identity) to a basis in the legacy
/// convention: normalised, then the x axis negated when `negate_x` (left
/// hands, whose legacy bases are left-handed; docs/skeleton.md 4.2).
Mat3 quat_to_legacy_basis(double x, double y, double z, double w, bool negate_x);
/// rotation_to_quat into an array, with the identity for a degenerate
/// (zero) basis instead of NaNs (the take writer's packing).
void basis_to_quat(const Mat3& basis, double q[4]);

/// Unit quaternion {x, y, z, w} (w last) of a rotation matrix, the inverse
/// of quat_to_basis (Shepperd's method, normalised, w >= 0). `r` must be a
/// proper rotation (det +1).
std::array<double, 4> rotation_to_quat(const Mat3& r);

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadToDeg = 180.0 / kPi;
constexpr double kDegToRad = kPi / 180.0;

}  // namespace rosemotion
