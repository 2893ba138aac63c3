#pragma once
// SPH smoothing kernels W(r, h) with support 2h, normalised in Dim = 2 or 3 dimensions.
// They sit in the innermost pair loop, so each is a handful of multiplies with max() in place
// of branches, and everything is constexpr so a kernel chosen at compile time inlines fully.
// The solver builds the gradient as dW/dr * (x_i - x_j) / r.

namespace anvil {

namespace kernel_detail {

constexpr double pi = 3.14159265358979323846;

// For a double or a four-lane vector (lanes.hpp): the shapes below are written once for
// both, so the pair loops' lanes compute the same bits as a scalar evaluation.
template <class T>
constexpr T positive(T x) {
  return x > 0.0 ? x : T{};
}

template <int Dim>
constexpr double inverse_power(double h) {
  if constexpr (Dim == 2) {
    return 1.0 / (h * h);
  } else {
    return 1.0 / (h * h * h);
  }
}

}  // namespace kernel_detail

// Monaghan & Lattanzio (1985) cubic B-spline, the paper's kernel (method.md section 1).
// With q = r/h: W = sigma/h^d * (1 - 3/2 q^2 + 3/4 q^3) on [0,1), sigma/h^d * (2-q)^3/4 on
// [1,2). Written as (2-q)_+^3/4 - (1-q)_+^3, which is the same polynomial on both pieces.
template <int Dim>
struct CubicSplineKernel {
  static_assert(Dim == 2 || Dim == 3, "SPH kernels are defined for 2-D and 3-D");
  static constexpr double support = 2.0;  // in units of h
  static constexpr double sigma = Dim == 2 ? 10.0 / (7.0 * kernel_detail::pi)
                                           : 1.0 / kernel_detail::pi;

  static constexpr double value(double r, double h) {
    return sigma * kernel_detail::inverse_power<Dim>(h) * shape(r / h);
  }

  static constexpr double derivative(double r, double h) {
    return sigma * kernel_detail::inverse_power<Dim>(h) / h * shape_derivative(r / h);
  }

  // W = sigma / h^d shape(q), dW/dr = sigma / h^(d+1) shape'(q): for a pair loop that
  // evaluates both with one division by h.
  template <class T>
  static constexpr T shape(T q) {
    const T a = kernel_detail::positive<T>(2.0 - q);
    const T b = kernel_detail::positive<T>(1.0 - q);
    return 0.25 * a * a * a - b * b * b;
  }
  template <class T>
  static constexpr T shape_derivative(T q) {
    const T a = kernel_detail::positive<T>(2.0 - q);
    const T b = kernel_detail::positive<T>(1.0 - q);
    return 3.0 * b * b - 0.75 * a * a;
  }
};

// Wendland C2 (Wendland 1995; Dehnen & Aly 2012 for its use in SPH), stretched to support 2h:
// W = sigma/h^d * (1 - q/2)^4 (1 + 2q). Free of the pairing instability of the cubic spline at
// large neighbour counts.
template <int Dim>
struct WendlandC2Kernel {
  static_assert(Dim == 2 || Dim == 3, "SPH kernels are defined for 2-D and 3-D");
  static constexpr double support = 2.0;  // in units of h
  static constexpr double sigma = Dim == 2 ? 7.0 / (4.0 * kernel_detail::pi)
                                           : 21.0 / (16.0 * kernel_detail::pi);

  static constexpr double value(double r, double h) {
    return sigma * kernel_detail::inverse_power<Dim>(h) * shape(r / h);
  }

  static constexpr double derivative(double r, double h) {
    return sigma * kernel_detail::inverse_power<Dim>(h) / h * shape_derivative(r / h);
  }

  template <class T>
  static constexpr T shape(T q) {
    const T t = kernel_detail::positive<T>(1.0 - 0.5 * q);
    const T t2 = t * t;
    return t2 * t2 * (1.0 + 2.0 * q);
  }
  // d/dq [(1 - q/2)^4 (1 + 2q)] simplifies to -5q (1 - q/2)^3.
  template <class T>
  static constexpr T shape_derivative(T q) {
    const T t = kernel_detail::positive<T>(1.0 - 0.5 * q);
    return -5.0 * q * t * t * t;
  }
};

}  // namespace anvil
