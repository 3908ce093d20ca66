// Buffer sizes from caller counts: a wrapped product would let a small buffer pass a size check.
#pragma once

#include <cstddef>
#include <initializer_list>
#include <string>

#include "common/error.h"

namespace scp {

// The product of the factors; fails naming `what` when it does not fit in size_t.
inline size_t checked_product(std::initializer_list<size_t> factors, const std::string& what) {
    size_t product = 1;
    for (size_t factor : factors)
        if (__builtin_mul_overflow(product, factor, &product))
            fail(SCP_ERR_INVALID_ARGUMENT, what + ": the element count overflows size_t");
    return product;
}

}  // namespace scp
