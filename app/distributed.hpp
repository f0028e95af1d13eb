// Independent work items spread over the processes of an MPI job (`mpirun -n N seqsync eval|sweep`),
// their results gathered on rank 0, which alone prints and writes; a plain run (no MPI launcher)
// runs them all in this process. MPI stays out of the libraries: this file of the command-line
// tool is the only one that uses it, through the module of mpi_transport.hpp, opened only under an
// MPI launcher (SEQSYNC_BUILD_MPI; without it an MPI launch is refused).
#pragma once

#include <functional>
#include <string>

namespace seqsync::cli {

// Whether an MPI launcher started this process, from the environment it sets (OMPI_COMM_WORLD_SIZE,
// PMIX_RANK, PMI_SIZE), read before any MPI call: a plain run never initialises MPI.
bool mpi_launched();

// Call first in main(). Under an MPI launch, ranks other than 0 stay quiet about the errors of
// their command line and configuration (every rank reads the same ones; rank 0 reports them) until
// run_work_items starts MPI.
void prepare_distribution();

// Runs run(0) ... run(count - 1), each on up to `threads` threads of its process, and calls
// on_result(item, bytes) with every item's result on the process that reports (rank 0; the only
// one in a plain run), one call at a time, in the order they finish. Under MPI, item i runs on
// rank i mod N; rank 0 receives the others' results as they finish. Items must not depend on where
// they run. Returns whether this process reports: a false return (rank > 0) must print and write
// nothing. An error of an item on a rank > 0 is reported by that rank (naming it) and ends the
// whole job (MPI_Abort) with the error's exit code.
bool run_work_items(int count, int threads, const std::function<std::string(int)>& run,
                    const std::function<void(int, std::string)>& on_result);

// Ends the process's part of an MPI job with the command's exit code: MPI_Finalize after success,
// MPI_Abort with the code after a failure (so no rank waits for one that stopped). Returns the code.
int finish_distribution(int exit_code);

// Whether this process prints results (false only on ranks > 0 of an MPI job).
bool reporting_process();

}  // namespace seqsync::cli
