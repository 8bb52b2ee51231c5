/* The sparse Jacobian dy_sundials hands KLU: the model's nonzeros in place and
 * every diagonal entry present, so CVODE's I - gamma J (SUNMatScaleAddI) works
 * in J's own storage. A 3 x 3 pattern missing the diagonal of columns 0 and 1:
 * column 0 rows {1}, column 1 rows {0, 2}, column 2 rows {2}. Prints what is
 * wrong and exits 1, or exits 0. */
#include <stdio.h>
#include <string.h>

#include "dy_sundials.h"

static const int column_start[] = {0, 1, 3, 4};
static const int row[] = {1, 0, 2, 2};

/* The runtime library's driver asks for the model it runs; this test runs none. */
const dy_model *dy_main_model(void)
{
    return NULL;
}

static int expect(int ok, const char *what)
{
    if (!ok)
        printf("wrong: %s\n", what);
    return ok ? 0 : 1;
}

int main(void)
{
    static const sunindextype want_start[] = {0, 2, 5, 6};
    static const sunindextype want_rows[] = {0, 1, 0, 1, 2, 2};
    static const double want_data[] = {1.0, -2.0, -4.0, 1.0, -6.0, -7.0};
    double x0[3] = {0.0, 0.0, 0.0};
    dy_model m;
    dy_callbacks rs;
    dy_sundials s;
    sunrealtype *data;
    int k, wrong = 0;
    memset(&m, 0, sizeof m);
    m.n_states = 3;
    m.jac_nnz = 4;
    m.jac_column_start = column_start;
    m.jac_row = row;
    dy_callbacks_init(&rs, &m, NULL, NULL);
    if (dy_sundials_create(&s, 3, x0) != 0 || dy_sundials_linear(&s, &m, DY_LINEAR_KLU, &rs) != 0)
        return expect(0, "the KLU solver was not created");
    for (k = 0; k < 4; ++k)
        dy_jacobian_values(&rs, s.J)[k] = 1.0 + k;
    wrong += expect(dy_jacobian_store(&rs, s.J, 0.0) == 0, "the store failed");
    data = SUNSparseMatrix_Data(s.J);
    SUNMatScaleAddI(-2.0, s.J); /* I - 2 J, as CVODE's linear setup */
    wrong += expect(SUNSparseMatrix_NNZ(s.J) == 6 && SUNSparseMatrix_Data(s.J) == data,
                    "I - gamma J left J's storage (a diagonal entry was missing)");
    for (k = 0; k <= 3; ++k)
        wrong += expect(SUNSparseMatrix_IndexPointers(s.J)[k] == want_start[k], "column start");
    for (k = 0; k < 6; ++k) {
        wrong += expect(SUNSparseMatrix_IndexValues(s.J)[k] == want_rows[k], "row index");
        wrong += expect(SUNSparseMatrix_Data(s.J)[k] == want_data[k], "value");
    }
    dy_sundials_free(&s);
    return wrong ? 1 : 0;
}
