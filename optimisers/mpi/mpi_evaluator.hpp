#pragma once
// One optimisation over MPI ranks (docs/command_line.md, `vsopt optimise --mpi`): rank 0 runs the
// optimiser and the harness; each batch of evaluations (finite-difference probes, a population)
// is split over every rank, rank 0 included, and the values come back in the batch's order, so
// that the history is the serial run's. The other ranks only evaluate what rank 0 sends them.
// Built only with -DVSOPT_MPI=ON (Debian's Open MPI, libopenmpi-dev). A rank that dies ends the
// job: mpirun (and srun --kill-on-bad-exit=1) then stops every rank.
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "optimisers/objective.hpp"

namespace vsopt::optimisers::mpi {

// MPI_Init on construction, MPI_Finalize on destruction: one per process, for its whole life.
class Session {
 public:
  Session();
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  // True on every rank when `ok` is true on every rank (a collective call: every rank must make
  // it). Every rank reads the same input; they go on together only if all of them could, since
  // rank 0 would otherwise wait for a rank that has gone.
  bool AllOk(bool ok) const;
  // The MPI library's version line (Open MPI's "Open MPI v4.1.4, ..."), for the provenance.
  static std::string LibraryVersion();

 private:
  int rank_ = 0;
  int size_ = 1;
};

// Rank 0's objective: the objective itself for single evaluations and gradients, and each batch
// split over every rank of the session. kSerial, so that the harness passes a whole batch in one
// call (the ranks, not threads, split it). The destructor tells the other ranks to stop (they
// then return from Serve).
class DistributedObjective final : public Objective {
 public:
  // `local`: rank 0's own copy of the objective, built as every other rank builds its own.
  DistributedObjective(const Session& session, const Objective& local);
  ~DistributedObjective() override;
  DistributedObjective(const DistributedObjective&) = delete;
  DistributedObjective& operator=(const DistributedObjective&) = delete;

  std::string name() const override { return local_.name(); }
  const std::vector<Variable>& variables() const override { return local_.variables(); }
  const std::vector<ConstraintInfo>& constraints() const override { return local_.constraints(); }
  const std::vector<std::string>& criterion_names() const override {
    return local_.criterion_names();
  }
  ThreadSafety thread_safety() const override { return ThreadSafety::kSerial; }
  bool has_gradient() const override { return local_.has_gradient(); }
  std::optional<KnownOptimum> known_optimum() const override { return local_.known_optimum(); }
  std::size_t n_residuals() const override { return local_.n_residuals(); }
  const std::vector<std::string>& objective_names() const override {
    return local_.objective_names();
  }
  std::vector<double> reference_point() const override { return local_.reference_point(); }
  std::optional<KnownFront> known_front() const override { return local_.known_front(); }
  int ranks() const { return size_; }

 protected:
  Evaluation DoEvaluate(std::span<const double> x) const override { return local_.Evaluate(x); }
  // Design k goes to rank k mod size; rank 0 evaluates its share while the others evaluate
  // theirs. An exception on another rank's objective is thrown here (std::runtime_error naming
  // the rank) once every rank has answered.
  std::vector<Evaluation> DoEvaluateBatch(std::span<const std::vector<double>> xs) const override;
  Gradient DoEvaluateGradient(std::span<const double> x) const override {
    return local_.EvaluateGradient(x);
  }

 private:
  const Objective& local_;
  int size_;
};

// The other ranks: evaluates what rank 0 sends with `objective` (built from the same command
// line as rank 0's) until rank 0 says stop.
void Serve(const Session& session, const Objective& objective);

}  // namespace vsopt::optimisers::mpi
