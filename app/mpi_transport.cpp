// libseqsync_mpi.so: MPI's C API behind the table of mpi_transport.hpp.
#include "mpi_transport.hpp"

#include <mpi.h>

namespace {

int start(int* rank, int* size) {
  int provided = 0;
  if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) return 1;
  MPI_Comm_rank(MPI_COMM_WORLD, rank);
  MPI_Comm_size(MPI_COMM_WORLD, size);
  return provided < MPI_THREAD_FUNNELED ? 2 : 0;
}

void abort_job(int code) { MPI_Abort(MPI_COMM_WORLD, code); }

void send(const char* data, int bytes, int tag) {
  MPI_Send(const_cast<char*>(data), bytes, MPI_BYTE, 0, tag, MPI_COMM_WORLD);
}

int probe(int tag, int* source, int* bytes) {
  int arrived = 0;
  MPI_Status status;
  MPI_Iprobe(MPI_ANY_SOURCE, tag, MPI_COMM_WORLD, &arrived, &status);
  if (!arrived) return 0;
  MPI_Get_count(&status, MPI_BYTE, bytes);
  *source = status.MPI_SOURCE;
  return 1;
}

void receive(char* data, int bytes, int source, int tag) {
  MPI_Recv(data, bytes, MPI_BYTE, source, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
}

void finalize() { MPI_Finalize(); }

constexpr seqsync::cli::MpiTransport kTransport{start, abort_job, send, probe, receive, finalize};

}  // namespace

extern "C" __attribute__((visibility("default"))) const seqsync::cli::MpiTransport* seqsync_mpi_transport() {
  return &kTransport;
}
