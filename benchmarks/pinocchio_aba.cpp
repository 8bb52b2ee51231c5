// One ABA call of pinocchio on the planar n-link chain, timed in C++.
#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
int main(int argc, char **argv) {
    using namespace pinocchio;
    const int n = std::atoi(argv[1]);
    const double length = 0.5, mass = 1.0, inertia = 0.02;
    Model model;
    JointIndex parent = 0;
    for (int i = 0; i < n; ++i) {
        SE3 placement(Eigen::Matrix3d::Identity(), Eigen::Vector3d(i ? length : 0.0, 0, 0));
        parent = model.addJoint(parent, JointModelRZ(), placement, "j" + std::to_string(i));
        model.appendBodyToJoint(parent, Inertia(mass, Eigen::Vector3d(length / 2, 0, 0),
                                                Eigen::Matrix3d::Identity() * inertia), SE3::Identity());
    }
    model.gravity.linear(Eigen::Vector3d(0, -9.81, 0));
    Data data(model);
    Eigen::VectorXd q(n), v = Eigen::VectorXd::Zero(n), tau = Eigen::VectorXd::Zero(n);
    for (int i = 0; i < n; ++i) q[i] = 0.1 * (i + 1);
    const long calls = 200000;
    double sink = 0;
    auto a = std::chrono::steady_clock::now();
    for (long k = 0; k < calls; ++k) { q[0] += 1e-12; sink += aba(model, data, q, v, tau)[n - 1]; }
    auto b = std::chrono::steady_clock::now();
    std::printf("%.6g %g\n", std::chrono::duration<double, std::nano>(b - a).count() / calls, sink);
}
