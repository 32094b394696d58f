// The entry point of libvsopt_mpi.so (mpi_plugin.hpp): mpi_evaluator.hpp's session behind Ranks.
#include "optimisers/mpi/mpi_plugin.hpp"

#include <memory>

#include "optimisers/mpi/mpi_evaluator.hpp"

namespace vsopt::optimisers::mpi {
namespace {

class SessionRanks final : public Ranks {
 public:
  int rank() const override { return session_.rank(); }
  int size() const override { return session_.size(); }
  bool AllOk(bool ok) const override { return session_.AllOk(ok); }
  void Serve(const Objective& objective) const override { mpi::Serve(session_, objective); }
  std::unique_ptr<Objective> Distribute(const Objective& local) const override {
    return std::make_unique<DistributedObjective>(session_, local);
  }

 private:
  Session session_;
};

}  // namespace
}  // namespace vsopt::optimisers::mpi

extern "C" vsopt::optimisers::mpi::Ranks* vsopt_plugin_mpi_start() {
  return new vsopt::optimisers::mpi::SessionRanks();
}
