#include "optimisers/mpi/mpi_evaluator.hpp"

#include <mpi.h>

#include <cstdint>
#include <cstring>
#include <exception>
#include <stdexcept>

namespace vsopt::optimisers::mpi {
namespace {

// Messages: rank 0 sends a worker its points (kWork, the doubles of each point one after the
// other) or kStop (empty); the worker answers kWork with kResult (the bytes of Pack).
constexpr int kWork = 1;
constexpr int kStop = 2;
constexpr int kResult = 3;

// What a worker returns per point: an evaluation, or the message of an exception its objective
// threw (a programming or configuration error: rank 0 throws it on).
enum class Outcome : std::uint8_t { kEvaluation = 0, kException = 1 };

void Check(int code, const char* call) {
  if (code != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + call + " failed");
}

class Writer {
 public:
  template <class T>
  void Put(const T& value) {
    const auto* bytes = reinterpret_cast<const char*>(&value);
    data_.insert(data_.end(), bytes, bytes + sizeof(T));
  }
  void Put(const std::vector<double>& values) {
    Put(static_cast<std::uint64_t>(values.size()));
    const auto* bytes = reinterpret_cast<const char*>(values.data());
    data_.insert(data_.end(), bytes, bytes + values.size() * sizeof(double));
  }
  void Put(const std::string& text) {
    Put(static_cast<std::uint64_t>(text.size()));
    data_.insert(data_.end(), text.begin(), text.end());
  }
  const std::vector<char>& data() const { return data_; }

 private:
  std::vector<char> data_;
};

class Reader {
 public:
  explicit Reader(const std::vector<char>& data) : data_(data) {}
  template <class T>
  T Get() {
    T value;
    Take(&value, sizeof(T));
    return value;
  }
  std::vector<double> GetVector() {
    std::vector<double> values(Get<std::uint64_t>());
    Take(values.data(), values.size() * sizeof(double));
    return values;
  }
  std::string GetString() {
    std::string text(Get<std::uint64_t>(), '\0');
    Take(text.data(), text.size());
    return text;
  }

 private:
  void Take(void* out, std::size_t n) {
    if (at_ + n > data_.size()) throw std::runtime_error("MPI: a truncated result message");
    std::memcpy(out, data_.data() + at_, n);
    at_ += n;
  }
  const std::vector<char>& data_;
  std::size_t at_ = 0;
};

void Pack(Writer& w, const Evaluation& e) {
  w.Put(Outcome::kEvaluation);
  w.Put(static_cast<std::uint8_t>(e.ok));
  w.Put(e.value);
  w.Put(e.objectives);
  w.Put(e.constraints);
  w.Put(e.criteria);
  w.Put(e.residuals);
  w.Put(e.failure_reason);
}

// One received evaluation; an exception another rank sent is thrown with its rank.
Evaluation Unpack(Reader& r, int rank) {
  if (r.Get<Outcome>() == Outcome::kException) {
    throw std::runtime_error("rank " + std::to_string(rank) + ": " + r.GetString());
  }
  Evaluation e;
  e.ok = r.Get<std::uint8_t>() != 0;
  e.value = r.Get<double>();
  e.objectives = r.GetVector();
  e.constraints = r.GetVector();
  e.criteria = r.GetVector();
  e.residuals = r.GetVector();
  e.failure_reason = r.GetString();
  return e;
}

}  // namespace

Session::Session() {
  int initialised = 0;
  Check(MPI_Initialized(&initialised), "MPI_Initialized");
  if (initialised) throw std::logic_error("mpi::Session: MPI is already initialised");
  Check(MPI_Init(nullptr, nullptr), "MPI_Init");
  // Errors come back as codes (and exceptions here) rather than aborting inside the library.
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  Check(MPI_Comm_rank(MPI_COMM_WORLD, &rank_), "MPI_Comm_rank");
  Check(MPI_Comm_size(MPI_COMM_WORLD, &size_), "MPI_Comm_size");
}

Session::~Session() { MPI_Finalize(); }

bool Session::AllOk(bool ok) const {
  int mine = ok ? 1 : 0, all = 0;
  Check(MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD), "MPI_Allreduce");
  return all == 1;
}

std::string Session::LibraryVersion() {
  char version[MPI_MAX_LIBRARY_VERSION_STRING];
  int length = 0;
  MPI_Get_library_version(version, &length);
  std::string text(version, static_cast<std::size_t>(length));
  // The first line only ("Open MPI v4.1.4, package: Debian OpenMPI, ...").
  text = text.substr(0, text.find('\n'));
  while (!text.empty() && (text.back() == '\0' || text.back() == ' ')) text.pop_back();
  return text;
}

DistributedObjective::DistributedObjective(const Session& session, const Objective& local)
    : local_(local), size_(session.size()) {
  if (session.rank() != 0) throw std::logic_error("mpi::DistributedObjective: only on rank 0");
}

DistributedObjective::~DistributedObjective() {
  for (int r = 1; r < size_; ++r) MPI_Send(nullptr, 0, MPI_DOUBLE, r, kStop, MPI_COMM_WORLD);
}

std::vector<Evaluation> DistributedObjective::DoEvaluateBatch(
    std::span<const std::vector<double>> xs) const {
  const std::size_t n = xs.size();
  const std::size_t ranks = static_cast<std::size_t>(size_);
  // Send every other rank its share first, then evaluate rank 0's while they work.
  std::vector<int> busy;
  for (std::size_t r = 1; r < ranks && r < n; ++r) {
    std::vector<double> share;
    for (std::size_t k = r; k < n; k += ranks)
      share.insert(share.end(), xs[k].begin(), xs[k].end());
    Check(MPI_Send(share.data(), static_cast<int>(share.size()), MPI_DOUBLE, static_cast<int>(r),
                   kWork, MPI_COMM_WORLD),
          "MPI_Send");
    busy.push_back(static_cast<int>(r));
  }
  std::vector<Evaluation> out(n);
  std::exception_ptr error;
  try {
    std::vector<std::vector<double>> own;
    for (std::size_t k = 0; k < n; k += ranks) own.push_back(xs[k]);
    std::vector<Evaluation> values = local_.EvaluateBatch(own);
    for (std::size_t k = 0, j = 0; k < n; k += ranks, ++j) out[k] = std::move(values[j]);
  } catch (...) {
    error = std::current_exception();  // thrown once every other rank has answered
  }
  for (int r : busy) {
    MPI_Status status;
    Check(MPI_Probe(r, kResult, MPI_COMM_WORLD, &status), "MPI_Probe");
    int bytes = 0;
    Check(MPI_Get_count(&status, MPI_BYTE, &bytes), "MPI_Get_count");
    std::vector<char> data(static_cast<std::size_t>(bytes));
    Check(MPI_Recv(data.data(), bytes, MPI_BYTE, r, kResult, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
          "MPI_Recv");
    Reader reader(data);
    try {
      for (std::size_t k = static_cast<std::size_t>(r); k < n; k += ranks) {
        out[k] = Unpack(reader, r);
      }
    } catch (...) {
      if (!error) error = std::current_exception();
    }
  }
  if (error) std::rethrow_exception(error);
  return out;
}

void Serve(const Session& session, const Objective& objective) {
  if (session.rank() == 0) throw std::logic_error("mpi::Serve: not on rank 0");
  const std::size_t dimension = objective.dimension();
  for (;;) {
    MPI_Status status;
    Check(MPI_Probe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &status), "MPI_Probe");
    int count = 0;
    Check(MPI_Get_count(&status, MPI_DOUBLE, &count), "MPI_Get_count");
    std::vector<double> share(static_cast<std::size_t>(count));
    Check(MPI_Recv(share.data(), count, MPI_DOUBLE, 0, status.MPI_TAG, MPI_COMM_WORLD,
                   MPI_STATUS_IGNORE),
          "MPI_Recv");
    if (status.MPI_TAG == kStop) return;
    std::vector<std::vector<double>> designs;
    for (std::size_t at = 0; dimension > 0 && at + dimension <= share.size(); at += dimension) {
      designs.emplace_back(share.begin() + static_cast<std::ptrdiff_t>(at),
                           share.begin() + static_cast<std::ptrdiff_t>(at + dimension));
    }
    Writer w;
    try {
      for (const Evaluation& e : objective.EvaluateBatch(designs)) Pack(w, e);
    } catch (const std::exception& e) {
      w = Writer();
      w.Put(Outcome::kException);
      w.Put(std::string(e.what()));
    }
    Check(MPI_Send(w.data().data(), static_cast<int>(w.data().size()), MPI_BYTE, 0, kResult,
                   MPI_COMM_WORLD),
          "MPI_Send");
  }
}

}  // namespace vsopt::optimisers::mpi
