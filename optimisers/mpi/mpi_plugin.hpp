#pragma once
// `vsopt optimise --mpi` opens Open MPI on first use: the MPI side (mpi_evaluator.hpp) is a
// plug-in of its own, libvsopt_mpi.so beside libvsopt_optimisers.so, so that no other command
// loads Open MPI and the eight shared objects it brings (0.9 ms of every start; bench/README.md).
// This header is the core's view of it and needs no MPI.
#include <memory>

#include "optimisers/objective.hpp"

namespace vsopt::optimisers::mpi {

// This process's MPI session (MPI_Init to MPI_Finalize, for the object's life) as `optimise
// --mpi` uses it: mpi_evaluator.hpp's Session, Serve and DistributedObjective behind one object.
class Ranks {
 public:
  virtual ~Ranks() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  // Session::AllOk: true on every rank when `ok` is true on every rank (collective).
  virtual bool AllOk(bool ok) const = 0;
  // The other ranks: evaluate what rank 0 sends with `objective` until rank 0 says stop.
  virtual void Serve(const Objective& objective) const = 0;
  // Rank 0: `local` with every batch split over the ranks (DistributedObjective); it tells the
  // other ranks to stop when destroyed, which must happen before this object's destruction.
  virtual std::unique_ptr<Objective> Distribute(const Objective& local) const = 0;
};

// Opens libvsopt_mpi.so on the first call and starts the session. std::runtime_error naming the
// file and the loader's reason when the plug-in cannot be opened (family_plugins.cpp).
std::unique_ptr<Ranks> StartRanks();

}  // namespace vsopt::optimisers::mpi

// The plug-in's entry point (extern "C": looked up by name): a new session, owned by the caller.
extern "C" vsopt::optimisers::mpi::Ranks* vsopt_plugin_mpi_start();
