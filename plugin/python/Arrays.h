#pragma once
// Eigen values as numpy arrays for the soro Python module (copies: soro's values change at every
// sample, and a view would change, or dangle, under the Python code holding it).
#include "fem/Actuation.h"

#include <Eigen/Core>
#include <pybind11/numpy.h>

#include <algorithm>
#include <vector>

namespace soro::python {

// A matrix as a float64 array of its shape, in Eigen's column-major (Fortran) order: a plain copy,
// and numpy's products on it (A @ x) then add up in the order Eigen's do, so that a law written in
// Python computes what the same law in C++ does, bit for bit.
inline pybind11::array_t<double> asArray(const Eigen::MatrixXd& values) {
    pybind11::array_t<double, pybind11::array::f_style> out(
        {static_cast<pybind11::ssize_t>(values.rows()), static_cast<pybind11::ssize_t>(values.cols())});
    std::copy(values.data(), values.data() + values.size(), out.mutable_data());
    return out;
}
// A vector as a 1-D array, or with `columns` as a (size / columns, columns) one (3: points).
inline pybind11::array_t<double> asArray(const Eigen::VectorXd& values, pybind11::ssize_t columns = 0) {
    pybind11::array_t<double> out = columns ? pybind11::array_t<double>({static_cast<pybind11::ssize_t>(values.size()) / columns, columns})
                                            : pybind11::array_t<double>(static_cast<pybind11::ssize_t>(values.size()));
    std::copy(values.data(), values.data() + values.size(), out.mutable_data());
    return out;
}
// Flags as a bool array.
inline pybind11::array_t<bool> asArray(const std::vector<bool>& values) {
    pybind11::array_t<bool> out(static_cast<pybind11::ssize_t>(values.size()));
    std::copy(values.begin(), values.end(), out.mutable_data());
    return out;
}
// One limit of every actuator (e.g. &fem::ActuatorLimits::maxForce), in the actuators' order.
inline Eigen::VectorXd limitColumn(const std::vector<fem::ActuatorLimits>& limits, double fem::ActuatorLimits::*field) {
    Eigen::VectorXd values(static_cast<Eigen::Index>(limits.size()));
    for (size_t i = 0; i < limits.size(); ++i) values[static_cast<Eigen::Index>(i)] = limits[i].*field;
    return values;
}
// The same array, made read-only (numpy's writeable flag off): values soro gives, not soro's to set.
template <class T, int Flags>
pybind11::array_t<T, Flags> readOnly(pybind11::array_t<T, Flags> a) {
    pybind11::detail::array_proxy(a.ptr())->flags &= ~pybind11::detail::npy_api::NPY_ARRAY_WRITEABLE_;
    return a;
}

}  // namespace soro::python
