// Bump allocator for short-lived objects (BSDFs at a hit, the surface responses of gather points): reset when
// what was made in it is no longer needed.
#pragma once

#include <cstddef>
#include <memory>
#include <new>
#include <utility>
#include <vector>

namespace lc {

class ScratchBuffer {
  public:
    explicit ScratchBuffer(size_t size = 64 * 1024) : size_(size), buffer_(new std::byte[size]) {}
    ScratchBuffer(const ScratchBuffer&) = delete;
    ScratchBuffer& operator=(const ScratchBuffer&) = delete;

    void* alloc(size_t bytes, size_t align) {
        offset_ = (offset_ + align - 1) & ~(align - 1);
        if (offset_ + bytes > size_) grow(bytes + align);
        void* p = buffer_.get() + offset_;
        offset_ += bytes;
        return p;
    }
    // Objects made here must be trivially destructible or not need their destructor run.
    template <typename T, typename... Args>
    T* make(Args&&... args) {
        return new (alloc(sizeof(T), alignof(T))) T(std::forward<Args>(args)...);
    }
    void reset() {
        offset_ = 0;
        retired_.clear();
    }

  private:
    void grow(size_t atLeast) {
        retired_.push_back(std::move(buffer_));
        size_ = std::max(size_ * 2, atLeast);
        buffer_.reset(new std::byte[size_]);
        offset_ = 0;
    }
    size_t size_, offset_ = 0;
    std::unique_ptr<std::byte[]> buffer_;
    std::vector<std::unique_ptr<std::byte[]>> retired_;
};

}  // namespace lc
