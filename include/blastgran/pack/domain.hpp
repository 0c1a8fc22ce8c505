#pragma once
// Domains a packer fills: a region bounded by walls, optionally reduced by a symmetry.
//  * annulus: R_in <= |x| <= R_out, the paper's 2D ring and 3D spherical shell; reduced to a
//    2D sector (rotationally periodic or between two mirror lines), a 3D octant or the 1/48
//    fundamental domain 0 <= z <= y <= x,
//  * box [lo, hi]^D, each axis walled or periodic,
//  * cylinder (3D): |x_xy| <= R, 0 <= z <= H, the container of the uniaxial compression test.
// Walls are hard limits a grain must not cross (curved ones included). Symmetry boundaries are
// not walls: they are the dem::Symmetry<D> transform table, and a grain must not overlap any
// image of any grain (itself included) under it, exactly as the DEM engine will see it.
#include <blastgran/core/error.hpp>
#include <blastgran/core/rng.hpp>
#include <blastgran/core/vec.hpp>
#include <blastgran/dem/symmetry.hpp>

#include <fmt/core.h>

#include <array>
#include <cmath>
#include <numbers>
#include <string>

namespace blastgran::pack {

template <int D>
class Domain {
 public:
  enum class Shape { annulus, box, cylinder };
  using VecD = Vec<D>;

  /// Annulus (2D ring) or spherical shell (3D), optionally reduced by `symmetry`
  /// (rotational sector or mirrors through the origin).
  static Domain annulus(double r_in_m, double r_out_m, dem::Symmetry<D> symmetry = dem::Symmetry<D>::none()) {
    require(r_in_m >= 0.0 && r_out_m > r_in_m, "annulus radii must satisfy 0 <= R_in ({} m) < R_out ({} m)",
            r_in_m, r_out_m);
    require(symmetry.kind() != dem::Symmetry<D>::Kind::periodic_box,
            "an annulus cannot be reduced by a periodic box; use a sector or mirror planes");
    Domain d(Shape::annulus, std::move(symmetry));
    d.r_in_ = r_in_m;
    d.r_out_ = r_out_m;
    return d;
  }

  /// 2D sector 0 <= angle <= theta of a ring: rotationally periodic, or between mirror lines
  /// (then theta must be pi/n).
  static Domain ring_sector(double r_in_m, double r_out_m, double theta_rad,
                            bool mirror = false) requires(D == 2) {
    if (mirror) {
      const double n = std::numbers::pi / theta_rad;
      require(std::abs(n - std::round(n)) < 1e-9, "a mirror sector needs theta = 180/n deg; got {} deg",
              theta_rad * 180.0 / std::numbers::pi);
      return annulus(r_in_m, r_out_m, dem::Symmetry<D>::mirror_wedge(theta_rad));
    }
    return annulus(r_in_m, r_out_m, dem::Symmetry<D>::rotational_sector(theta_rad));
  }
  static Domain shell_octant(double r_in_m, double r_out_m) requires(D == 3) {
    return annulus(r_in_m, r_out_m, dem::Symmetry<D>::octant());
  }
  static Domain shell_fundamental_48(double r_in_m, double r_out_m) requires(D == 3) {
    return annulus(r_in_m, r_out_m, dem::Symmetry<D>::fundamental_48());
  }

  /// Box [lo, hi]; periodic[d] makes axis d periodic, otherwise it has walls.
  static Domain box(const VecD& lo, const VecD& hi, std::array<bool, D> periodic = {}) {
    bool any = false;
    for (int k = 0; k < D; ++k) any = any || periodic[k];
    Domain d(Shape::box, any ? dem::Symmetry<D>::periodic_box(lo, hi, periodic) : dem::Symmetry<D>::none());
    for (int k = 0; k < D; ++k)
      require(hi[k] > lo[k], "box: hi[{}] = {} m must exceed lo[{}] = {} m", k, hi[k], k, lo[k]);
    d.lo_ = lo;
    d.hi_ = hi;
    d.periodic_ = periodic;
    return d;
  }

  /// Cylinder |x_xy| <= R, 0 <= z <= H with walls all round.
  static Domain cylinder(double radius_m, double height_m) requires(D == 3) {
    require(radius_m > 0.0 && height_m > 0.0, "cylinder radius {} m and height {} m must be positive",
            radius_m, height_m);
    Domain d(Shape::cylinder, dem::Symmetry<D>::none());
    d.r_out_ = radius_m;
    d.height_ = height_m;
    return d;
  }

  Shape shape() const { return shape_; }
  const dem::Symmetry<D>& symmetry() const { return symmetry_; }
  double r_in() const { return r_in_; }      // m (annulus)
  double r_out() const { return r_out_; }    // m (annulus outer radius, cylinder radius)
  double height() const { return height_; }  // m (cylinder)
  const VecD& lo() const { return lo_; }
  const VecD& hi() const { return hi_; }

  /// Area (2D) or volume (3D) of the reduced domain [m^D].
  double volume() const {
    switch (shape_) {
      case Shape::annulus: {
        const double full = D == 2
                                ? std::numbers::pi * (r_out_ * r_out_ - r_in_ * r_in_)
                                : 4.0 / 3.0 * std::numbers::pi * (std::pow(r_out_, 3) - std::pow(r_in_, 3));
        return full / symmetry_.copies();
      }
      case Shape::box:
        return (hi_ - lo_).prod();
      case Shape::cylinder:
        return std::numbers::pi * r_out_ * r_out_ * height_;
    }
    return 0.0;
  }

  /// Number of copies of the reduced domain in the full body (1 for boxes and cylinders).
  double copies() const { return shape_ == Shape::annulus ? symmetry_.copies() : 1.0; }

  /// Whether the point x lies in the reduced domain (walls and symmetry planes).
  bool contains_point(const VecD& x) const {
    return wall_depth(x) >= 0.0 && symmetry_.depth_inside(x) >= 0.0;
  }

  /// Distance from x to the nearest wall (positive inside; +inf if there are none).
  double wall_depth(const VecD& x) const {
    double depth = std::numeric_limits<double>::infinity();
    for_each_wall(x, [&](double distance, const VecD&) { depth = std::min(depth, distance); });
    return depth;
  }

  /// Calls f(distance, inward_normal) for every wall: distance from x to the wall, positive on
  /// the inside. A grain of radius r at x overlaps a wall by r - distance when that is > 0.
  template <class F>
  void for_each_wall(const VecD& x, F&& f) const {
    switch (shape_) {
      case Shape::annulus: {
        const double rho = x.norm();
        const VecD radial = rho > 0.0 ? VecD(x / rho) : unit(0);
        if (r_in_ > 0.0) f(rho - r_in_, radial);
        f(r_out_ - rho, VecD(-radial));
        break;
      }
      case Shape::box:
        for (int k = 0; k < D; ++k) {
          if (periodic_[k]) continue;
          f(x[k] - lo_[k], unit(k));
          f(hi_[k] - x[k], VecD(-unit(k)));
        }
        break;
      case Shape::cylinder: {
        VecD radial = x;
        radial[D - 1] = 0.0;
        const double rho = radial.norm();
        f(r_out_ - rho, rho > 0.0 ? VecD(-radial / rho) : unit(0));
        f(x[D - 1], unit(D - 1));
        f(height_ - x[D - 1], VecD(-unit(D - 1)));
        break;
      }
    }
  }

  /// A point uniformly distributed in the reduced domain (rejection from the full shape).
  VecD sample_point(Rng& rng) const {
    for (int attempt = 0; attempt < 100000; ++attempt) {
      VecD x = VecD::Zero();
      switch (shape_) {
        case Shape::annulus: {
          const double a = std::pow(r_in_, D), b = std::pow(r_out_, D);
          const double rho = std::pow(a + (b - a) * rng.uniform(), 1.0 / D);
          x = rho * random_direction(rng);
          break;
        }
        case Shape::box:
          for (int k = 0; k < D; ++k) x[k] = rng.uniform(lo_[k], hi_[k]);
          break;
        case Shape::cylinder: {
          if constexpr (D == 3) {
            const double rho = r_out_ * std::sqrt(rng.uniform());
            const double angle = 2.0 * std::numbers::pi * rng.uniform();
            x = VecD(rho * std::cos(angle), rho * std::sin(angle), height_ * rng.uniform());
          }
          break;
        }
      }
      if (symmetry_.depth_inside(x) >= 0.0) return x;
    }
    fail<Error>("domain sampling failed: the reduced domain is empty (internal error)");
  }

  /// The radial coordinate profiles use: |x| (annulus), |x_xy| (cylinder), x_0 (box).
  double radial_coordinate(const VecD& x) const {
    if (shape_ == Shape::annulus) return x.norm();
    if (shape_ == Shape::cylinder) return std::hypot(x[0], x[1]);
    return x[0];
  }

  /// Corners of an axis-aligned box holding the reduced domain [m].
  std::pair<VecD, VecD> bounding_box() const {
    if (shape_ == Shape::box) return {lo_, hi_};
    if (shape_ == Shape::cylinder) {
      VecD lo = VecD::Constant(-r_out_), hi = VecD::Constant(r_out_);
      lo[D - 1] = 0.0;
      hi[D - 1] = height_;
      return {lo, hi};
    }
    return {VecD::Constant(-r_out_), VecD::Constant(r_out_)};
  }

  std::string describe() const {
    switch (shape_) {
      case Shape::annulus: {
        std::string what = D == 2 ? "ring" : "shell";
        std::string reduced;
        using K = typename dem::Symmetry<D>::Kind;
        if (symmetry_.kind() == K::rotational_sector)
          reduced = fmt::format(", periodic sector {:.4g} deg",
                                symmetry_.sector_angle() * 180.0 / std::numbers::pi);
        else if (symmetry_.kind() == K::mirror)
          reduced = fmt::format(", mirror domain 1/{}", int(std::lround(symmetry_.copies())));
        return fmt::format("{} R_in = {:.6g} mm, R_out = {:.6g} mm{}", what, r_in_ * 1e3, r_out_ * 1e3,
                           reduced);
      }
      case Shape::box:
        return fmt::format("box {} mm wide", (hi_ - lo_).maxCoeff() * 1e3);
      case Shape::cylinder:
        return fmt::format("cylinder R = {:.6g} mm, H = {:.6g} mm", r_out_ * 1e3, height_ * 1e3);
    }
    return {};
  }

 private:
  Domain(Shape shape, dem::Symmetry<D> symmetry) : shape_(shape), symmetry_(std::move(symmetry)) {}

  static VecD unit(int k) {
    VecD e = VecD::Zero();
    e[k] = 1.0;
    return e;
  }
  static VecD random_direction(Rng& rng) {
    const double angle = 2.0 * std::numbers::pi * rng.uniform();
    if constexpr (D == 2) {
      return VecD(std::cos(angle), std::sin(angle));
    } else {
      const double z = rng.uniform(-1.0, 1.0);
      const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
      return VecD(s * std::cos(angle), s * std::sin(angle), z);
    }
  }

  Shape shape_;
  dem::Symmetry<D> symmetry_;
  double r_in_ = 0.0, r_out_ = 0.0, height_ = 0.0;
  VecD lo_ = VecD::Zero(), hi_ = VecD::Zero();
  std::array<bool, D> periodic_{};
};

}  // namespace blastgran::pack
