// The MPI calls of `mpirun -n N seqsync eval|sweep` (app/distributed.cpp), in a module of their own
// (libseqsync_mpi.so, built with SEQSYNC_BUILD_MPI): the seqsync executable does not link Open MPI,
// whose libraries cost every process about 8 ms of loading and relocation before main
// (`seqsync --version` 7 ms without them, 15 to 19 ms with), and opens this module only when an MPI
// launcher started it. The table below is the module's whole interface; both sides are built from
// the same tree by the same compiler.
#pragma once

#include <cstddef>

namespace seqsync::cli {

struct MpiTransport {
  // MPI_Init_thread(MPI_THREAD_FUNNELED), then the rank and size of MPI_COMM_WORLD. Returns 0, or 1
  // when MPI could not start, 2 when the library gives less than MPI_THREAD_FUNNELED.
  int (*start)(int* rank, int* size);
  // MPI_Abort(MPI_COMM_WORLD, code): ends every rank of the job.
  void (*abort)(int code);
  // MPI_Send of `bytes` to rank 0 with `tag` (bytes <= INT_MAX).
  void (*send)(const char* data, int bytes, int tag);
  // MPI_Iprobe for a message with `tag` from any rank: 1 and its source and size when one arrived.
  int (*probe)(int tag, int* source, int* bytes);
  // MPI_Recv of the probed message.
  void (*receive)(char* data, int bytes, int source, int tag);
  void (*finalize)();
};

}  // namespace seqsync::cli

// The module's one symbol (dlsym), a pointer to its table.
extern "C" const seqsync::cli::MpiTransport* seqsync_mpi_transport();
