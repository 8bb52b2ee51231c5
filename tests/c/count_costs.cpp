// count_costs.cpp - runs the functions of dy_embedded.h and dy_dense.h on a number type
// that counts its operations, and prints for each case the counts next to what
// dy_costs.h declares: "<case> <kind> <counted> <declared>".
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

namespace {

std::map<std::string, long> counted, declared;

struct number {
    double v;
    number(double value = 0) : v(value) {}
};

number tally(const char *kind, double value)
{
    ++counted[kind];
    return value;
}

number operator+(number a, number b) { return tally("add", a.v + b.v); }
number operator-(number a, number b) { return tally("add", a.v - b.v); }
number operator*(number a, number b) { return tally("mul", a.v * b.v); }
number operator/(number a, number b) { return tally("div", a.v / b.v); }
number &operator+=(number &a, number b) { return a = a + b; }
number &operator-=(number &a, number b) { return a = a - b; }
number &operator*=(number &a, number b) { return a = a * b; }
bool operator>(number a, number b)
{
    ++counted["compare"];
    return a.v > b.v;
}
bool operator<(number a, number b) { return b > a; }
bool operator<=(number a, number b) { return !(a > b); }
bool operator>=(number a, number b) { return !(b > a); }
bool operator==(number a, number b)
{
    ++counted["compare"];
    return a.v == b.v;
}
number count_fabs(number a) { return tally("count_fabs", std::fabs(a.v)); }
number count_sqrt(number a) { return tally("count_sqrt", std::sqrt(a.v)); }

}  // namespace

#define DY_REAL number
#define DY_FABS count_fabs
#define DY_SQRT count_sqrt
#include "dy_costs.h"
#include "dy_embedded.h"
#include "dy_newton.h"

#define DY_NAME(kind) DY_NAME_(kind)
#define DY_NAME_(kind) #kind
#define DECLARE(kind, count) declared[DY_NAME(kind)] += (count);

namespace {

// f and J of a linear model with a well-conditioned matrix, in uncounted arithmetic
int size;  // the model's n: the runtime's callbacks carry no size
double entry(int i, int j) { return i == j ? -2.0 - i : 1.0 / (1 + i + 2 * j + size); }

void model_rhs(void *, number, const number *x, number *xdot)
{
    ++counted["rhs"];
    for (int i = 0; i < size; ++i) {
        double s = 0.0;
        for (int j = 0; j < size; ++j)
            s += entry(i, j) * x[j].v;
        xdot[i] = s;
    }
}

// the block of the states block_index[0 .. block_size): what the step solves implicitly
int block_size = 0;
const int *block_index = nullptr;

void model_jac(void *, number, const number *, const number *, number *J)
{
    ++counted["jac"];
    for (int j = 0; j < block_size; ++j)
        for (int i = 0; i < block_size; ++i)
            J[i + block_size * j] = entry(block_index[i], block_index[j]);
}

// g(z) = z^3 + z - c per component: Newton converges in a few whole steps from z = 1
void cubic_residual(void *, const number *z, number *F, number *J)
{
    ++counted["residual"];
    for (int i = 0; i < size; ++i) {
        const double v = z[i].v;
        F[i] = v * v * v + v - (3.0 + i);
        if (J)
            for (int j = 0; j < size; ++j)
                J[i + size * j] = i == j ? 3.0 * v * v + 1.0 : 0.0;
    }
}

void report(const std::string &name)
{
    std::map<std::string, long> kinds = counted;
    kinds.insert(declared.begin(), declared.end());
    for (const auto &kind : kinds)
        std::printf("%s %s %ld %ld\n", name.c_str(), kind.first.c_str(), counted[kind.first],
                    declared[kind.first]);
    counted.clear();
    declared.clear();
}

}  // namespace

int main()
{
    number x[8], work[256];
    int index[8];
    const number h = 0.01;
    for (int n = 1; n <= 6; ++n) {
        const std::string sizes = std::to_string(n);
        size = n;
        for (int i = 0; i < n; ++i) {
            x[i] = 0.5 + i;
            index[i] = i;
        }
        dy_step_euler(n, model_rhs, nullptr, 0, h, x, work);
        DY_STEP_EULER_COSTS(DECLARE, 1, n)
        report("euler/" + sizes);
        dy_step_rk4(n, model_rhs, nullptr, 0, h, x, work);
        DY_STEP_RK4_COSTS(DECLARE, 1, n)
        report("rk4/" + sizes);
        block_size = n;
        block_index = index;
        for (int iterations = 1; iterations <= 3; ++iterations) {
            dy_step_implicit_euler(n, model_rhs, model_jac, nullptr, 0, h, iterations, index, x,
                                   work);
            DY_STEP_IMPLICIT_EULER_COSTS(DECLARE, 1, n, iterations)
            report("implicit-euler/" + sizes + "/" + std::to_string(iterations));
        }
        for (int m = 1; m <= n; ++m) {
            const int implicit[8] = {n - 1, 0, 2, 1, 4, 3, 5, 6};
            block_size = m;
            block_index = implicit;
            dy_step_linearly_implicit_euler(n, m, implicit, model_rhs, model_jac, nullptr, 0, h,
                                            nullptr, x, work);
            DY_STEP_LINEARLY_IMPLICIT_EULER_COSTS(DECLARE, 1, n, m)
            report("linearly-implicit-euler/" + sizes + "/" + std::to_string(m));
        }
        number a[64], b[8];
        for (int j = 0; j < n; ++j) {
            b[j] = 1.0 + j;
            for (int i = 0; i < n; ++i)
                a[i + n * j] = entry(i, j) + (i == j ? 0.0 : entry(j, i));
        }
        dy_dense_lu_solve(n, a, b);
        DY_DENSE_LU_SOLVE_COSTS(DECLARE, 1, n)
        report("lu/" + sizes);
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i)  // diagonally dominant, positive diagonal: SPD
                a[i + n * j] = i == j ? 2.0 * n + i : 1.0 / (1 + i + j);
        dy_dense_cholesky_solve(n, a, b);
        DY_DENSE_CHOLESKY_SOLVE_COSTS(DECLARE, 1, n)
        report("cholesky/" + sizes);
    }
    for (int m = 1; m <= 4; ++m) {
        number z[4] = {1, 1, 1, 1};
        size = m;
        const int steps = dy_newton_solve(m, cubic_residual, nullptr, 1e-10, 1e-12, 20, z, work);
        DY_NEWTON_SOLVE_COSTS(DECLARE, 1, m, steps)
        report("newton/" + std::to_string(m) + "/" + std::to_string(steps));
    }
    // 5 states, groups {0, 3} and {1, 4}: column 2 is not differenced
    const int column_start[] = {0, 2, 4}, columns[] = {0, 3, 1, 4};
    const int entry_start[] = {0, 3, 5}, entry_row[] = {0, 1, 3, 2, 4},
              entry_column[] = {0, 0, 3, 1, 4}, entry_slot[] = {0, 1, 18, 7, 24};
    number scale[5] = {1, 1, 1, 1, 1}, J[25], f0[5] = {1, 2, 3, 4, 5}, xp[5], fg[5],
           increment[5];
    size = 5;
    dy_fd_jacobian(5, 2, column_start, columns, entry_start, entry_row, entry_column,
                   entry_slot, scale, 1e-8, model_rhs, nullptr, 0, x, f0, J, xp, fg, increment);
    DY_FD_JACOBIAN_COSTS(DECLARE, 1, 2, 4, 5)
    report("fd-jacobian/5");
    return 0;
}
