#pragma once
// Eigen values as numpy arrays for the soro Python module: read-only views of values soro keeps
// (no copy), and copies of values made for Python.
//
// A view holds a shared reference to what owns its data (the Simulation's State, a solver's
// ConstraintSpace: Simulation::shareState, ConstraintSolverTask::shareConstraintSpace), which soro
// never changes while it is shared (core/CopyOnWrite.h): a view keeps the values of the sample it
// was read at, as a copy would, and never dangles.
#include "fem/Actuation.h"

#include <Eigen/Core>
#include <pybind11/numpy.h>

#include <algorithm>
#include <memory>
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
// A capsule keeping `owner` alive: the base of views into it (freed with the last of them).
inline pybind11::capsule keepAlive(std::shared_ptr<const void> owner) {
    return pybind11::capsule(new std::shared_ptr<const void>(std::move(owner)),
                             [](void* p) { delete static_cast<std::shared_ptr<const void>*>(p); });
}
// A read-only view of a matrix that `owner` keeps, column-major (Fortran order, as Eigen stores
// it and as asArray copies it: numpy's products on it add up in the order Eigen's do).
inline pybind11::array_t<double> viewOf(const Eigen::MatrixXd& values, std::shared_ptr<const void> owner) {
    const auto rows = static_cast<pybind11::ssize_t>(values.rows()), cols = static_cast<pybind11::ssize_t>(values.cols());
    const auto item = static_cast<pybind11::ssize_t>(sizeof(double));
    if (values.size() == 0) return readOnly(asArray(values));  // nothing to view (Eigen has no buffer)
    return readOnly(pybind11::array_t<double>({rows, cols}, {item, item * rows}, values.data(), keepAlive(std::move(owner))));
}
// A read-only view of a vector that `owner` keeps: 1-D, or with `columns` (size / columns,
// columns), row by row (3: points x, y, z).
inline pybind11::array_t<double> viewOf(const Eigen::VectorXd& values, std::shared_ptr<const void> owner, pybind11::ssize_t columns = 0) {
    if (values.size() == 0) return readOnly(asArray(values, columns));
    const auto item = static_cast<pybind11::ssize_t>(sizeof(double));
    const auto n = static_cast<pybind11::ssize_t>(values.size());
    pybind11::capsule base = keepAlive(std::move(owner));
    return readOnly(columns ? pybind11::array_t<double>({n / columns, columns}, {item * columns, item}, values.data(), base)
                            : pybind11::array_t<double>({n}, {item}, values.data(), base));
}

}  // namespace soro::python
