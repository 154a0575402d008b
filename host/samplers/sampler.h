// Pixel samplers (pbrt-v4 chapter 8): each (pixel, sample index, dimension) maps to a deterministic value, so
// the image does not depend on thread count or tile order.
#pragma once

#include <algorithm>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "base/rng.h"
#include "base/vecmath.h"
#include "host/parser/params.h"

namespace lc {

struct PixelCoord {
    int x = 0, y = 0;
};

class Sampler {
  public:
    virtual ~Sampler() = default;
    int samplesPerPixel() const { return spp_; }
    // Starts sample `index` of `pixel`; dimension counting restarts at `dimension`.
    virtual void startPixelSample(PixelCoord pixel, int index, int dimension = 0) = 0;
    virtual float get1D() = 0;
    virtual Point2 get2D() = 0;
    // The film-plane offset for this sample (the first two dimensions of the sequence).
    virtual Point2 getPixel2D() { return get2D(); }
    // Consumes n dimensions whose values are not needed; later values are those get1D() n times would leave.
    virtual void skip(int n) {
        for (int i = 0; i < n; ++i) get1D();
    }
    // A copy for another thread (state not shared).
    virtual std::unique_ptr<Sampler> clone() const = 0;
    virtual std::string name() const = 0;

  protected:
    Sampler(int spp, uint64_t seed) : spp_(spp), seed_(seed) {}
    int spp_;
    uint64_t seed_;
};

// Uniform random samples from a PCG32 stream per (pixel, sample, seed). Final, with get1D/get2D inline, for the
// same reason as PaddedSobolSampler below.
class IndependentSampler final : public Sampler {
  public:
    IndependentSampler(int spp, uint64_t seed) : Sampler(spp, seed) {}
    void startPixelSample(PixelCoord pixel, int index, int dimension) override;
    float get1D() override { return rng_.uniform(); }
    Point2 get2D() override { return {rng_.uniform(), rng_.uniform()}; }
    std::unique_ptr<Sampler> clone() const override { return std::make_unique<IndependentSampler>(*this); }
    std::string name() const override { return "independent"; }

  private:
    RNG rng_;
};

// Jittered strata per dimension, strata permuted per pixel and dimension (pbrt-v4 8.5).
class StratifiedSampler : public Sampler {
  public:
    StratifiedSampler(int xSamples, int ySamples, bool jitter, uint64_t seed)
        : Sampler(xSamples * ySamples, seed), xSamples_(xSamples), ySamples_(ySamples), jitter_(jitter) {}
    void startPixelSample(PixelCoord pixel, int index, int dimension) override;
    float get1D() override;
    Point2 get2D() override;
    std::unique_ptr<Sampler> clone() const override { return std::make_unique<StratifiedSampler>(*this); }
    std::string name() const override { return "stratified"; }

  private:
    int xSamples_, ySamples_;
    bool jitter_;
    PixelCoord pixel_;
    int index_ = 0, dimension_ = 0;
    RNG rng_;
};

namespace padded_sobol {

// Bit reversal of a 32-bit value: a byte swap (one instruction) and bit swaps within the bytes.
inline uint32_t reverseBits32(uint32_t v) {
    v = __builtin_bswap32(v);
    v = ((v >> 4) & 0x0F0F0F0Fu) | ((v & 0x0F0F0F0Fu) << 4);
    v = ((v >> 2) & 0x33333333u) | ((v & 0x33333333u) << 2);
    return ((v >> 1) & 0x55555555u) | ((v & 0x55555555u) << 1);
}

// Nested uniform (Owen) scramble of a 32-bit fixed-point value v, Burley 2020 ("Practical Hash-based Owen
// Scrambling", JCGT 9(4)): reverse(laineKarrasPermutation(reverse(v), seed)), a Laine-Karras style hash on the
// bit-reversed value. Each step only lets lower bits affect higher ones, so the hash is a bijection of every
// [0, 2^k).
inline uint32_t laineKarrasPermutation(uint32_t v, uint32_t seed) {
    v += seed;
    v ^= v * 0x6c50b47cu;
    v ^= v * 0xb82f1e52u;
    v ^= v * 0xc7afe638u;
    v ^= v * 0x8d22f6e6u;
    return v;
}

// The top 24 bits as a float in [0, 1): exact (a float's mantissa holds them), so no value rounds up to 1 and
// each 2^-k stratum maps into itself.
inline float toUnitFloat(uint32_t v) { return float(int32_t(v >> 8)) * 0x1p-24f; }

// The second Sobol dimension: its generator matrix is Pascal's triangle mod 2 (direction numbers
// v_j = v_{j-1} ^ (v_{j-1} >> 1)); the first is van der Corput, reverseBits32.
constexpr uint32_t sobolDim1(uint32_t i) {
    uint32_t result = 0, v = 1u << 31;
    for (; i; i >>= 1, v ^= v >> 1)
        if (i & 1) result ^= v;
    return result;
}

// The Owen scramble works on bit-reversed values, so the sampler needs reverse(sobolDim1(i)). Both maps are
// linear over GF(2) in the bits of i, so it is the xor of one table entry per byte of i.
struct ReversedDim1Table {
    uint32_t byByte[4][256] = {};
    constexpr ReversedDim1Table() {
        for (int k = 0; k < 4; ++k)
            for (uint32_t b = 0; b < 256; ++b) {
                uint32_t v = sobolDim1(b << (8 * k)), r = 0;
                for (int bit = 0; bit < 32; ++bit) r |= ((v >> bit) & 1u) << (31 - bit);
                byByte[k][b] = r;
            }
    }
};
inline constexpr ReversedDim1Table kReversedDim1{};

inline uint32_t reversedSobolDim1(uint32_t i) {
    const auto& t = kReversedDim1.byByte;
    uint32_t r = t[0][i & 0xffu];
    if (i >> 8) r ^= t[1][(i >> 8) & 0xffu] ^ t[2][(i >> 16) & 0xffu] ^ t[3][i >> 24];
    return r;
}

// The permutation rounds and scrambling seeds of one dimension pair in one pixel (PaddedSobolSampler::DimKeys).
struct PairKeys {
    uint32_t owen0, owen1;
    const uint32_t* xorKey;  // 4 rounds
    const uint32_t* mulKey;
    uint32_t mask;  // the permutation's [0, 2^bits) mask
    int shift;
};
// Both values of the pair for samples 0 .. n-1 of a pixel (first[s], second[s]), for a power-of-two n <= 256
// (the permutation then needs no cycle walking and the permuted index fits one byte of the dimension-1 table):
// what get2D returns for each sample, computed a column at a time with SIMD where the CPU has AVX2
// (sampler.cpp).
void pairColumn(const PairKeys& k, int n, float* first, float* second);

}  // namespace padded_sobol

// Padded (0,2)-sequence sampler: every pair of dimensions takes the first two Sobol dimensions, with the
// sample index shuffled and the points Owen-scrambled per pixel and dimension pair (hash-based Owen
// scrambling, Burley 2020). Well stratified for power-of-two sample counts in every 2D projection.
// get1D and get2D are defined here so that callers holding the final type (the path tracer) inline them.
class PaddedSobolSampler final : public Sampler {
  public:
    PaddedSobolSampler(int spp, uint64_t seed);
    void startPixelSample(PixelCoord pixel, int index, int dimension) override;
    // The Owen scramble of sobolDim0(i) = reverse(i) is reverse(laineKarrasPermutation(i)).
    float get1D() override {
        const int dim = dimension_++;
        if (tableOn_ && dim < kTableDims) return column(dim)[index_];
        using namespace padded_sobol;
        const DimKeys& k = keys(dim);
        return toUnitFloat(reverseBits32(laineKarrasPermutation(permutedIndex(k), k.owen0)));
    }
    Point2 get2D() override {
        const int dim = dimension_;
        dimension_ += 2;
        if (tableOn_ && dim < kTableDims) {
            const float* c = column(dim);
            return {c[index_], c[spp_ + index_]};
        }
        return computed2D(dim);
    }
    // What get2D at `dim` returns, computed directly (without the table below).
    Point2 computed2D(int dim) {
        using namespace padded_sobol;
        const DimKeys& k = keys(dim);
        const uint32_t idx = permutedIndex(k);
        return {toUnitFloat(reverseBits32(laineKarrasPermutation(idx, k.owen0))),
                toUnitFloat(reverseBits32(laineKarrasPermutation(reversedSobolDim1(idx), k.owen1)))};
    }
    void skip(int n) override { dimension_ += n; }
    std::unique_ptr<Sampler> clone() const override { return std::make_unique<PaddedSobolSampler>(*this); }
    std::string name() const override { return "paddedsobol"; }

  private:
    // What a (pixel, dimension) pair draws from the pixel hash: the Owen-scrambling seeds of its two dimensions
    // and the round keys of its sample-index permutation. The same for all samples of a pixel, so they are
    // cached for the first kCachedDims dimensions while the pixel lasts (the render loop takes a pixel's
    // samples one after another).
    struct DimKeys {
        uint32_t stamp = 0;  // valid when equal to stamp_
        uint32_t owen0 = 0, owen1 = 0;
        uint32_t xorKey[4] = {}, mulKey[4] = {};  // xorKey masked to [0, 2^bits)
    };
    static constexpr int kCachedDims = 96;
    void computeKeys(int dim, DimKeys* k) const;
    const DimKeys& keys(int dim) {
        if (dim >= 0 && dim < kCachedDims) {
            DimKeys& k = cache_[dim];
            if (k.stamp != stamp_) {
                computeKeys(dim, &k);
                k.stamp = stamp_;
            }
            return k;
        }
        computeKeys(dim, &uncached_);
        return uncached_;
    }
    // permuteIndex(index % spp, spp, h) + index - index % spp of the original formulation, with the round keys
    // precomputed: a random permutation of the sample indices per dimension pair (padding). It must mix high
    // index bits into low ones: a Laine-Karras style hash would keep the lowest bit's parity, correlating every
    // dimension's first stratum (observed as non-converging images).
    uint32_t permutedIndex(const DimKeys& k) const {
        if (spp_ <= 1) return indexBase_;
        uint32_t v = indexLow_;
        do {
            // xorKey is masked already, and a product's low bits depend only on its factors' low bits: one
            // mask per round keeps v in [0, 2^bits) before the xorshift.
            for (int round = 0; round < 4; ++round) {
                v = ((v ^ k.xorKey[round]) * k.mulKey[round]) & permMask_;
                v ^= v >> permShift_;
            }
        } while (v >= uint32_t(spp_));
        return v + indexBase_;
    }

    PixelCoord pixel_;
    uint64_t pixelHash_ = 0;  // hash of (pixel, seed), computed once per pixel
    int index_ = 0, dimension_ = 0;
    uint32_t indexLow_ = 0, indexBase_ = 0;  // index_ % spp_ and index_ - index_ % spp_
    // The permutation of [0, spp): mask and xorshift of its rounds.
    uint32_t permMask_ = 0;
    int permShift_ = 1;
    uint32_t stamp_ = 1;  // changes with the pixel
    DimKeys cache_[kCachedDims];
    DimKeys uncached_;
    // The values of the first kTableDims dimensions for every sample of the pixel, each dimension's column
    // (both values of its pair for all samples) filled at once, with SIMD, when a sample first asks for it: one
    // at a time they made the Cornell box's path tracing ~20% slower than with the independent sampler, and the
    // table takes 10% off (1.41 s -> 1.27 s, 256x256, 64 spp). 32 dimensions cover about three path vertices; a
    // deeper table fills columns that few samples read (64 was slower, 16-32 alike). For power-of-two spp up
    // to 256 and sample indices below spp; other samples compute their values directly.
    static constexpr int kTableDims = 32, kTableMaxSpp = 256;
    const float* column(int dim) {
        if (columnStamp_[dim] != stamp_) fillColumn(dim);
        return &table_[size_t(dim) * 2 * size_t(spp_)];
    }
    void fillColumn(int dim);
    bool tableSpp_ = false;     // spp suits the table
    bool tableOn_ = false;      // ... and so does the current sample
    std::vector<float> table_;  // [dim][first, second][sample]
    uint32_t columnStamp_[kTableDims] = {};
};

// Sampler "name": independent, stratified, sobol / zsobol / paddedsobol / halton / pmj02bn (the
// low-discrepancy ones all map to PaddedSobolSampler; names other than paddedsobol warn once).
// `sppOverride` > 0 replaces "pixelsamples".
std::unique_ptr<Sampler> createSampler(const std::string& name, const ParameterDictionary& params, int sppOverride,
                                       uint64_t seed, const FileLoc& loc);

}  // namespace lc
