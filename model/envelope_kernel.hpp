#pragma once
// The SIMD part of DiscEnvelope (model internals, envelope_kernel.cpp).
namespace vsopt::model::internal {

// e[i] = max(e[i], padded[i + w + j] + lift[j + w]) over j in [-w, w] for the output points
// i in [begin, end), in blocks of `block` points from `begin` (a multiple of `block`); a row is
// skipped in a block where even the block's highest road sample plus its lift stays below the
// block's lowest road[i] (it cannot be the maximum there), block_max[b] being the highest padded
// sample of aligned block b.
struct EnvelopeRows {
  const double* padded = nullptr;
  const double* lift = nullptr;
  const double* block_max = nullptr;
  double* envelope = nullptr;
  long begin = 0, end = 0, half_width = 0, block = 64;
};
void EnvelopeMaxima(const EnvelopeRows& rows);

// e[j + k + extra] = max(itself, the touch candidate of road interval j) for every interval
// j in [begin, end) (end at most the road's samples - 1) of nonzero slope whose point lies in [0,
// points): where the disc rests on the interval's line (DiscEnvelope's second pass), |k| <= half
// width + 1. The candidates are computed in vectors, each as the scalar formula computes it, and
// applied in increasing j.
struct EnvelopeTouches {
  const double* heights = nullptr;
  double* envelope = nullptr;
  long begin = 0, end = 0, points = 0, extra = 0;
  double spacing = 0.0, radius = 0.0;
};
void EnvelopeTouchMaxima(const EnvelopeTouches& touches);

}  // namespace vsopt::model::internal
