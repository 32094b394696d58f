#pragma once
// The SIMD part of DiscEnvelope (model internals, envelope_kernel.cpp).
namespace vsopt::model::internal {

// e[i] = max(e[i], padded[i + w + j] + lift[j + w]) over j in [-w, w] for the output points
// i < points, in blocks of `block` points; a row is skipped in a block where even the block's
// highest road sample plus its lift stays below the block's lowest road[i] (it cannot be the
// maximum there), block_max[b] being the highest padded sample of aligned block b.
struct EnvelopeRows {
  const double* padded = nullptr;
  const double* lift = nullptr;
  const double* block_max = nullptr;
  double* envelope = nullptr;
  long points = 0, half_width = 0, block = 64;
};
void EnvelopeMaxima(const EnvelopeRows& rows);

}  // namespace vsopt::model::internal
