#include "host/samplers/sampler.h"

#include <algorithm>
#include <cmath>

namespace lc {

static constexpr float kOneMinusEpsilon = 0x1.fffffep-1f;

void IndependentSampler::startPixelSample(PixelCoord pixel, int index, int dimension) {
    rng_.setSequence(hashValues(uint64_t(pixel.x), uint64_t(pixel.y), seed_, uint64_t(index)));
    for (int i = 0; i < dimension; ++i) rng_.nextUInt();
}

void StratifiedSampler::startPixelSample(PixelCoord pixel, int index, int dimension) {
    pixel_ = pixel;
    index_ = index;
    dimension_ = dimension;
    rng_.setSequence(hashValues(uint64_t(pixel.x), uint64_t(pixel.y), seed_, uint64_t(index)));
}

// A keyed random permutation of [0, n): cycle-walking a bijection of [0, 2^bits) made of rounds of xor with a
// key, multiplication by a key-dependent odd number and a xorshift (each a bijection mod 2^bits; the xorshift
// carries high bits into low ones).
static int permuteIndex(int i, int n, uint64_t key) {
    if (n <= 1) return 0;
    int bits = 32 - __builtin_clz(uint32_t(n - 1));
    uint32_t mask = bits >= 32 ? 0xffffffffu : (1u << bits) - 1;
    int shift = std::max(1, bits / 2);
    uint32_t v = uint32_t(i);
    // Round keys from one hash of the key (rotations of it), so a permutation costs one mixBits.
    const uint64_t h = mixBits(key);
    do {
        for (int round = 0; round < 4; ++round) {
            uint64_t k = (h << (16 * round)) | (h >> ((64 - 16 * round) & 63));
            k ^= 0x9E3779B97F4A7C15ULL * uint64_t(round + 1);
            v = (v ^ uint32_t(k)) & mask;
            v = (v * (uint32_t(k >> 32) | 1u)) & mask;
            v ^= v >> shift;
        }
    } while (v >= uint32_t(n));
    return int(v);
}

float StratifiedSampler::get1D() {
    uint64_t key = hashValues(uint64_t(pixel_.x), uint64_t(pixel_.y), seed_, uint64_t(dimension_) + 1000);
    ++dimension_;
    int n = spp_;
    int stratum = permuteIndex(index_ % n, n, key);
    float delta = jitter_ ? rng_.uniform() : 0.5f;
    return std::min((float(stratum) + delta) / float(n), kOneMinusEpsilon);
}

Point2 StratifiedSampler::get2D() {
    uint64_t key = hashValues(uint64_t(pixel_.x), uint64_t(pixel_.y), seed_, uint64_t(dimension_) + 1000);
    dimension_ += 2;
    int stratum = permuteIndex(index_ % spp_, spp_, key);
    int x = stratum % xSamples_, y = stratum / xSamples_;
    float dx = jitter_ ? rng_.uniform() : 0.5f, dy = jitter_ ? rng_.uniform() : 0.5f;
    return {std::min((float(x) + dx) / float(xSamples_), kOneMinusEpsilon),
            std::min((float(y) + dy) / float(ySamples_), kOneMinusEpsilon)};
}

PaddedSobolSampler::PaddedSobolSampler(int spp, uint64_t seed) : Sampler(spp, seed) {
    if (spp > 1) {
        int bits = 32 - __builtin_clz(uint32_t(spp - 1));
        permMask_ = bits >= 32 ? 0xffffffffu : (1u << bits) - 1;
        permShift_ = std::max(1, bits / 2);
    }
    tableSpp_ = spp > 1 && spp <= kTableMaxSpp && (spp & (spp - 1)) == 0;
    if (tableSpp_) table_.assign(size_t(kTableDims) * 2 * size_t(spp), 0.f);
}

void PaddedSobolSampler::fillColumn(int dim) {
    const DimKeys& k = keys(dim);
    float* out = &table_[size_t(dim) * 2 * size_t(spp_)];
    padded_sobol::pairColumn({k.owen0, k.owen1, k.xorKey, k.mulKey, permMask_, permShift_}, spp_, out, out + spp_);
    columnStamp_[dim] = stamp_;
}

namespace padded_sobol {
namespace {

// permutedIndex and get2D's two values for each sample (no cycle walking: n is a power of two, so the masked
// rounds stay below n), in loops the compiler vectorizes. One loop per step, not one for everything: a column
// is only n/8 vectors long and each step is a chain of dependent multiplies, so a single loop waits on the
// chain's latency; the split loops take 130 ns instead of 235 ns for a column of 64 samples.
[[gnu::always_inline]] inline void pairColumnLoop(const PairKeys& k, int n, float* first, float* second) {
    uint32_t idx[256];
    for (int s = 0; s < n; ++s) {
        uint32_t v = uint32_t(s);
        for (int round = 0; round < 4; ++round) {
            v = ((v ^ k.xorKey[round]) * k.mulKey[round]) & k.mask;
            v ^= v >> k.shift;
        }
        idx[s] = v;
    }
    for (int s = 0; s < n; ++s) first[s] = toUnitFloat(reverseBits32(laineKarrasPermutation(idx[s], k.owen0)));
    for (int s = 0; s < n; ++s) idx[s] = kReversedDim1.byByte[0][idx[s]];
    for (int s = 0; s < n; ++s) second[s] = toUnitFloat(reverseBits32(laineKarrasPermutation(idx[s], k.owen1)));
}

#if defined(__x86_64__) && defined(__GNUC__)
[[gnu::target("avx2")]] void pairColumnAvx2(const PairKeys& k, int n, float* first, float* second) {
    pairColumnLoop(k, n, first, second);
}
#endif
void pairColumnBaseline(const PairKeys& k, int n, float* first, float* second) {
    pairColumnLoop(k, n, first, second);
}

}  // namespace

void pairColumn(const PairKeys& k, int n, float* first, float* second) {
#if defined(__x86_64__) && defined(__GNUC__)
    // (An AVX-512 version was slower here: 1.35 s against 1.29 s on the Cornell box.)
    static const bool avx2 = __builtin_cpu_supports("avx2");
    if (avx2) return pairColumnAvx2(k, n, first, second);
#endif
    pairColumnBaseline(k, n, first, second);
}

}  // namespace padded_sobol

void PaddedSobolSampler::startPixelSample(PixelCoord pixel, int index, int dimension) {
    if (pixel.x != pixel_.x || pixel.y != pixel_.y || pixelHash_ == 0) {
        pixelHash_ = hashValues(uint64_t(pixel.x), uint64_t(pixel.y), seed_) | 1;
        if (++stamp_ == 0) {  // wrapped: forget every entry
            for (DimKeys& k : cache_) k.stamp = 0;
            for (uint32_t& c : columnStamp_) c = 0;
            stamp_ = 1;
        }
    }
    pixel_ = pixel;
    index_ = index;
    tableOn_ = tableSpp_ && index >= 0 && index < spp_;
    dimension_ = dimension;
    indexLow_ = uint32_t(index % spp_);
    indexBase_ = uint32_t(index - index % spp_);
}

// The same keys as permuteIndex derives for the key hash(pixel, dim): one mixBits gives the dimension's hash h
// (its high half seeds the first dimension's scramble), a second the permutation's round keys (its low half
// seeds the second dimension's scramble).
void PaddedSobolSampler::computeKeys(int dim, DimKeys* k) const {
    const uint64_t h = mixBits(pixelHash_ ^ (uint64_t(dim) * 0x9E3779B97F4A7C15ULL));
    const uint64_t h2 = mixBits(h);
    k->owen0 = uint32_t(h >> 32);
    k->owen1 = uint32_t(h2);
    for (int round = 0; round < 4; ++round) {
        uint64_t r = (h2 << (16 * round)) | (h2 >> ((64 - 16 * round) & 63));
        r ^= 0x9E3779B97F4A7C15ULL * uint64_t(round + 1);
        k->xorKey[round] = uint32_t(r) & permMask_;
        k->mulKey[round] = uint32_t(r >> 32) | 1u;
    }
}

std::unique_ptr<Sampler> createSampler(const std::string& name, const ParameterDictionary& params, int sppOverride,
                                       uint64_t seed, const FileLoc& loc) {
    seed = uint64_t(params.getOneInt("seed", int(seed)));
    if (name == "stratified") {
        int xs = params.getOneInt("xsamples", 4), ys = params.getOneInt("ysamples", 4);
        bool jitter = params.getOneBool("jitter", true);
        if (sppOverride > 0) {
            // Keep the strata square-ish for the requested count.
            xs = std::max(1, int(std::sqrt(float(sppOverride))));
            ys = std::max(1, sppOverride / xs);
            if (xs * ys != sppOverride) {
                xs = sppOverride;
                ys = 1;
            }
        }
        if (xs < 1 || ys < 1) errorAt(loc, "stratified sampler needs xsamples and ysamples >= 1");
        return std::make_unique<StratifiedSampler>(xs, ys, jitter, seed);
    }
    int spp = params.getOneInt("pixelsamples", 16);
    if (sppOverride > 0) spp = sppOverride;
    if (spp < 1) errorAt(params.locationOf("pixelsamples"), "pixelsamples must be >= 1");
    if (name == "independent") return std::make_unique<IndependentSampler>(spp, seed);
    if (name == "sobol" || name == "zsobol" || name == "paddedsobol" || name == "halton" || name == "pmj02bn") {
        if (name != "paddedsobol")
            warnOnce(loc, "sampler \"" + name + "\" is rendered with the padded Owen-scrambled Sobol sampler");
        params.markUsed("randomization");
        return std::make_unique<PaddedSobolSampler>(spp, seed);
    }
    errorAt(loc, "unknown sampler \"" + name + "\" (supported: independent, stratified, sobol, zsobol, "
                 "paddedsobol, halton, pmj02bn)");
}

}  // namespace lc
