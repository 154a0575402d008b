// PCG32 random numbers (O'Neill 2014): small state, fast, reproducible streams per pixel and per thread.
#pragma once

#include <cstdint>
#include <cstring>

namespace lc {

class RNG {
  public:
    RNG() : state_(0x853c49e6748fea9bULL), inc_(0xda3e39cb94b95bdbULL) {}
    RNG(uint64_t seqIndex, uint64_t offset = 0x853c49e6748fea9bULL) { setSequence(seqIndex, offset); }
    void setSequence(uint64_t seqIndex, uint64_t offset = 0x853c49e6748fea9bULL) {
        state_ = 0u;
        inc_ = (seqIndex << 1u) | 1u;
        nextUInt();
        state_ += offset;
        nextUInt();
    }
    uint32_t nextUInt() {
        uint64_t old = state_;
        state_ = old * 0x5851f42d4c957f2dULL + inc_;
        uint32_t xorshifted = uint32_t(((old >> 18u) ^ old) >> 27u);
        uint32_t rot = uint32_t(old >> 59u);
        return (xorshifted >> rot) | (xorshifted << ((~rot + 1u) & 31));
    }
    // Uniform in [0, 1).
    float uniform() { return float(nextUInt() >> 8) * 0x1p-24f; }

  private:
    uint64_t state_, inc_;
};

// The bits of a float, to hash values into deterministic decisions.
inline uint64_t floatBits(float f) {
    uint32_t u;
    std::memcpy(&u, &f, sizeof u);
    return u;
}

// 64-bit hash for decorrelating seeds (MurmurHash3 finalizer).
inline uint64_t mixBits(uint64_t v) {
    v ^= (v >> 31);
    v *= 0x7fb5d329728ea185ULL;
    v ^= (v >> 27);
    v *= 0x81dadef4bc2dd44dULL;
    v ^= (v >> 33);
    return v;
}
inline uint64_t hashValues(uint64_t a, uint64_t b = 0, uint64_t c = 0, uint64_t d = 0) {
    return mixBits(a * 0x9E3779B97F4A7C15ULL ^ mixBits(b + 0x632BE59BD9B4E019ULL) ^
                   mixBits(c + 0x8CB92BA72F3D8DD7ULL) * 3 ^ mixBits(d + 0x4F1BBCDCBFA53E0BULL) * 5);
}

}  // namespace lc
