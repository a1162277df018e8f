// Catch2 main for every cubefsi test: initialises MPI, runs the tests on all
// ranks, and fails the process on every rank if any rank failed, so mpiexec's
// exit status tells the truth. Failures are printed by the rank that saw them.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>
#include <mpi.h>

int main(int argc, char** argv) {
    MPI_Init(&argc, &argv);
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    Catch::Session session;
    int status = session.applyCommandLine(argc, argv);
    if (status == 0) {
        status = session.run();
    }
    int worst = 0;
    MPI_Allreduce(&status, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    MPI_Finalize();
    return worst == 0 ? 0 : 1;
}
