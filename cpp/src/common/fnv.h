// FNV-1a 64-bit hashing, used to fingerprint a model so states from another model are refused.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace scp {

class Fnv1a64 {
public:
    void add(const void* data, size_t size) {
        const auto* bytes = static_cast<const unsigned char*>(data);
        for (size_t i = 0; i < size; ++i) {
            hash_ ^= bytes[i];
            hash_ *= 1099511628211ULL;
        }
    }
    void add(const std::string& text) {
        const uint64_t length = text.size();
        add(&length, sizeof length);
        add(text.data(), text.size());
    }
    template <typename T>
    void add_value(const T& value) { add(&value, sizeof value); }
    uint64_t value() const { return hash_; }

private:
    uint64_t hash_ = 14695981039346656037ULL;
};

}  // namespace scp
